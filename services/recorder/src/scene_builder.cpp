#include <recorder/scene.hpp>

#include <scene/cdr.hpp>
#include <wire/cdr.hpp>

#include <algorithm>
#include <array>
#include <cmath>

namespace msk::recorder {
namespace {

namespace fx = msk::scene;
namespace w = msk::wire;

enum Channel : size_t { kScene = 0, kTransforms = 1, kSeries = 2 };

// Each joint's coordinates under the names its definition gives (joint_k without one).
void append_joint_coordinates(const w::JointCentres& j, const std::map<std::string, std::vector<std::string>>& names_of,
                              std::vector<fx::NamedValue>& values) {
  for (const auto& joint : j.joints) {
    const auto names = names_of.find(joint.joint);
    for (size_t k = 0; k < joint.coordinates.size(); ++k)
      values.push_back({names != names_of.end() && k < names->second.size() ? names->second[k]
                                                                            : joint.joint + "_" + std::to_string(k),
                        joint.coordinates[k]});
  }
}

/// Colours as the viewer's page draws them (services/viewer/web/src/colours.js, model.js).
fx::Color hex(uint32_t rgb, double a = 1) {
  return {((rgb >> 16) & 0xff) / 255.0, ((rgb >> 8) & 0xff) / 255.0, (rgb & 0xff) / 255.0, a};
}
constexpr std::array<uint32_t, 8> kMusclePalette = {0xff8800, 0x00cc44, 0xee00ee, 0x00c8ff,
                                                    0xffe600, 0x8844ff, 0x88ff00, 0xff0066};
constexpr double kMuscleOpacity = 0.6;
constexpr double kMarkerDiameter = 0.014;  // m: a marker ball
constexpr double kFibreStrainRange = 0.2;  // the fibre colour map spans ±20 % length change

fx::Color part_colour(w::PartKind kind) {
  switch (kind) {
    case w::PartKind::PART_OBSTACLE:
      return hex(0x8a919c, 0.5);
    case w::PartKind::PART_SKIN:
      return hex(0xd8c0a8, 0.12);
    default:
      return hex(0xe6dfcc);
  }
}

/// Blue (shortened) through white to red (lengthened), as the page's fibre map.
fx::Color strain_colour(double strain) {
  const double t = std::isfinite(strain) ? std::clamp(strain / kFibreStrainRange, -1.0, 1.0) : -1.0;
  const std::array<double, 3> white{0.97, 0.97, 0.97},
      end = t < 0 ? std::array{0.13, 0.35, 0.85} : std::array{0.85, 0.12, 0.12};
  const double a = std::abs(t);
  return {white[0] + (end[0] - white[0]) * a, white[1] + (end[1] - white[1]) * a, white[2] + (end[2] - white[2]) * a,
          1};
}

fx::Time time_of(int64_t ns) {
  const int64_t t = std::max<int64_t>(ns, 0);
  return {static_cast<uint32_t>(t / 1000000000), static_cast<uint32_t>(t % 1000000000)};
}

fx::Pose identity() { return {{0, 0, 0}, {0, 0, 0, 1}}; }

fx::SceneEntity entity(std::string id, std::string frame, int64_t stamp_ns, const w::FrameHeader* header) {
  fx::SceneEntity e;
  e.timestamp = time_of(stamp_ns);
  e.frame_id = std::move(frame);
  e.id = std::move(id);
  if (header) e.metadata.push_back({"frame", std::to_string(header->frame_index)});
  return e;
}

template <class F>
std::vector<fx::Point3> points_of(const std::vector<F>& xyz) {
  std::vector<fx::Point3> out(xyz.size() / 3);
  for (size_t i = 0; i < out.size(); ++i) out[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
  return out;
}

/// Segments 0-1, 1-2, ... of a polyline of `n` points, as a line list's indices from `first`.
void add_polyline_indices(std::vector<uint32_t>& out, uint32_t first, uint32_t n) {
  for (uint32_t k = 0; k + 1 < n; ++k) {
    out.push_back(first + k);
    out.push_back(first + k + 1);
  }
}

fx::LinePrimitive line_list(std::vector<fx::Point3> points, fx::Color colour, double thickness_px) {
  fx::LinePrimitive l;
  l.type = fx::LineType::LINE_LIST;
  l.pose = identity();
  l.thickness = thickness_px;
  l.scale_invariant = true;
  add_polyline_indices(l.indices, 0, static_cast<uint32_t>(points.size()));
  l.points = std::move(points);
  l.color = colour;
  return l;
}

SceneMessage scene_of(fx::SceneEntity e) {
  std::string key = e.id;
  fx::SceneUpdate u;
  u.entities.push_back(std::move(e));
  return {kScene, cdr::encode(u), std::move(key)};
}

/// receive_ns - source_ns in ms. The stamp comes off the wire, so the difference may not fit
/// an int64: it is taken in uint64 (exact up to 2^64) with the sign from the comparison.
double latency_ms(int64_t receive_ns, int64_t source_ns) {
  const auto r = static_cast<uint64_t>(receive_ns), s = static_cast<uint64_t>(source_ns);
  return receive_ns >= source_ns ? static_cast<double>(r - s) / 1e6 : -static_cast<double>(s - r) / 1e6;
}

SceneMessage series_of(std::string topic, std::string instance, const w::FrameHeader& h, int64_t receive_ns,
                       std::vector<fx::NamedValue> values) {
  std::string key = topic + " " + instance;
  const fx::FrameSeries s{std::move(topic), std::move(instance), h.frame_index,
                          latency_ms(receive_ns, h.source_stamp_ns), std::move(values)};
  return {kSeries, cdr::encode(s), std::move(key)};
}

}  // namespace

std::span<const SceneChannel> scene_channels() {
  static const std::array<SceneChannel, 3> channels{
      SceneChannel{"foxglove/scene", "foxglove::SceneUpdate", fx::idl_file_text("foxglove_scene.idl")},
      SceneChannel{"foxglove/transforms", "foxglove::FrameTransforms", fx::idl_file_text("foxglove_scene.idl")},
      SceneChannel{"foxglove/series", "msk::FrameSeries", fx::idl_file_text("frame_series.idl")}};
  return channels;
}

std::optional<std::string_view> scene_schema(std::string_view type_name) {
  for (const auto& c : scene_channels())
    if (c.type_name == type_name) return c.schema;
  return std::nullopt;
}

std::vector<SceneMessage> SceneBuilder::add(std::string_view type, std::span<const std::byte> bytes,
                                            int64_t receive_ns) {
  std::vector<SceneMessage> out;
  if (type == "msk::ModelInfo") {
    muscles_ = cdr::decode<w::ModelInfo>(bytes).muscles;
  } else if (type == "msk::MuscleDefinition") {
    const auto m = cdr::decode<w::MuscleDefinition>(bytes);
    mesh_of_muscle_[m.muscle] = m.mesh_part;
  } else if (type == "msk::JointDefinition") {
    const auto j = cdr::decode<w::JointDefinition>(bytes);
    coordinates_[j.name] = j.coordinates;
  } else if (type == "msk::MarkerSet") {
    marker_names_ = cdr::decode<w::MarkerSet>(bytes).names;
  } else if (type == "msk::MeshPart") {
    auto m = cdr::decode<w::MeshPart>(bytes);
    parts_[m.part] = Part{static_cast<int>(m.kind), m.region, m.triangles};
    if (m.kind == w::PartKind::PART_MUSCLE) return out;  // drawn deformed, from muscle/mesh
    // A rigid part rides on its region's frame: its rest vertices are that frame's coordinates.
    fx::SceneEntity e = entity("bones/" + m.part, m.region, receive_ns, nullptr);
    e.frame_locked = true;
    e.triangles.push_back({identity(), points_of(m.vertices), part_colour(m.kind), {}, std::move(m.triangles)});
    out.push_back(scene_of(std::move(e)));
  } else if (type == "msk::RegionPoses") {
    const auto p = cdr::decode<w::RegionPoses>(bytes);
    fx::FrameTransforms t;
    for (const auto& r : p.poses) {
      const auto& q = r.transform.q;  // w x y z on the wire; x y z w in Foxglove
      t.transforms.push_back({time_of(p.header.source_stamp_ns),
                              "world",
                              r.region,
                              {r.transform.t[0], r.transform.t[1], r.transform.t[2]},
                              {q[1], q[2], q[3], q[0]}});
    }
    out.push_back({kTransforms, cdr::encode(t), "world"});
    out.push_back(series_of("motion/regions", p.subject, p.header, receive_ns, {}));
  } else if (type == "msk::MarkerFrame") {
    const auto m = cdr::decode<w::MarkerFrame>(bytes);
    fx::SceneEntity e = entity("markers", "world", m.header.source_stamp_ns, &m.header);
    for (size_t i = 0; i < m.valid.size() && 3 * i + 2 < m.positions.size(); ++i) {
      if (!m.valid[i]) continue;
      const fx::Pose at{{m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]}, {0, 0, 0, 1}};
      e.spheres.push_back({at, {kMarkerDiameter, kMarkerDiameter, kMarkerDiameter}, hex(0xf4f4f4)});
    }
    const auto shown = static_cast<double>(e.spheres.size());
    out.push_back(scene_of(std::move(e)));
    out.push_back(series_of("motion/markers", m.subject, m.header, receive_ns, {{"markers_valid", shown}}));
  } else if (type == "msk::JointCentres") {
    const auto j = cdr::decode<w::JointCentres>(bytes);
    std::vector<fx::NamedValue> values;
    // Solved by inverse kinematics, the frame carries every coordinate of the model by name.
    for (size_t k = 0; k < std::min(j.coordinate_names.size(), j.coordinate_values.size()); ++k)
      values.push_back({j.coordinate_names[k], j.coordinate_values[k]});
    if (j.marker_errors.markers_used > 0) {
      values.push_back({"marker_error_total_squared", j.marker_errors.total_squared_error});
      values.push_back({"marker_error_rms", j.marker_errors.rms});
      values.push_back({"marker_error_max", j.marker_errors.max});
    }
    if (j.coordinate_names.empty()) append_joint_coordinates(j, coordinates_, values);
    out.push_back(series_of("motion/joints", j.subject, j.header, receive_ns, std::move(values)));
  } else if (type == "msk::LineOfActionPaths") {
    out = lines_of(cdr::decode<w::LineOfActionPaths>(bytes), receive_ns);
  } else if (type == "msk::DeformedMesh") {
    out = muscle_of(cdr::decode<w::DeformedMesh>(bytes), receive_ns);
  } else if (type == "msk::FibreSet") {
    out = fibres_of(cdr::decode<w::FibreSet>(bytes), receive_ns);
  }
  return out;
}

size_t SceneBuilder::muscle_index(const std::string& muscle) const {
  const auto it = std::find(muscles_.begin(), muscles_.end(), muscle);
  return it == muscles_.end() ? 0 : static_cast<size_t>(it - muscles_.begin());
}

std::vector<SceneMessage> SceneBuilder::lines_of(const w::LineOfActionPaths& p, int64_t receive_ns) const {
  // The page draws a muscle's lines in its colour lightened 45 % towards white.
  fx::Color c = hex(kMusclePalette[muscle_index(p.muscle) % kMusclePalette.size()]);
  c = {c.r + (1 - c.r) * 0.45, c.g + (1 - c.g) * 0.45, c.b + (1 - c.b) * 0.45, 1};
  fx::SceneEntity e = entity("lines/" + p.muscle, "world", p.header.source_stamp_ns, &p.header);
  std::vector<fx::NamedValue> values;
  for (const auto& l : p.lines) {
    std::vector<fx::Point3> points;
    for (const auto& v : l.points) points.push_back({v.x, v.y, v.z});
    e.lines.push_back(line_list(std::move(points), c, 3));
    values.push_back({l.name + "_length", l.length});
    for (size_t k = 0; k < std::min(l.moment_arm_coordinates.size(), l.moment_arms.size()); ++k)
      values.push_back({l.name + "_moment_arm_" + l.moment_arm_coordinates[k], l.moment_arms[k]});
  }
  return {scene_of(std::move(e)),
          series_of("muscle/lines", p.subject + "/" + p.muscle, p.header, receive_ns, std::move(values))};
}

std::vector<SceneMessage> SceneBuilder::muscle_of(const w::DeformedMesh& m, int64_t receive_ns) const {
  const auto mesh = mesh_of_muscle_.find(m.muscle);
  const auto part = parts_.find(mesh == mesh_of_muscle_.end() ? m.muscle : mesh->second);
  if (part == parts_.end()) return {};  // no topology yet: nothing to draw the vertices with
  fx::SceneEntity e = entity("muscles/" + m.muscle, "world", m.header.source_stamp_ns, &m.header);
  const uint32_t rgb = kMusclePalette[muscle_index(m.muscle) % kMusclePalette.size()];
  e.triangles.push_back({identity(), points_of(m.vertices), hex(rgb, kMuscleOpacity), {}, part->second.triangles});
  return {scene_of(std::move(e)),
          series_of("muscle/mesh", m.subject + "/" + m.muscle, m.header, receive_ns,
                    {{"volume_error_percent", m.diagnostics.volume_error_percent},
                     {"penetrating_vertices", static_cast<double>(m.diagnostics.penetrating_vertices)}})};
}

std::vector<SceneMessage> SceneBuilder::fibres_of(const w::FibreSet& f, int64_t receive_ns) const {
  fx::SceneEntity e = entity("fibres/" + f.muscle, "world", f.header.source_stamp_ns, &f.header);
  std::vector<fx::NamedValue> values;
  const size_t per_fibre = static_cast<size_t>(f.segment_count) + 1;
  for (uint32_t k = 0; k < f.fibre_count && (k + 1) * per_fibre * 3 <= f.points.size(); ++k) {
    std::vector<fx::Point3> points(per_fibre);
    for (size_t p = 0; p < per_fibre; ++p) {
      const float* xyz = f.points.data() + (k * per_fibre + p) * 3;
      points[p] = {xyz[0], xyz[1], xyz[2]};
    }
    const double length = k < f.lengths.size() ? f.lengths[k] : NAN;
    const double rest = k < f.rest_lengths.size() ? f.rest_lengths[k] : NAN;
    const double strain = length / rest - 1;
    e.lines.push_back(line_list(std::move(points), strain_colour(strain), 1.5));
    values.push_back({"fibre_" + std::to_string(k) + "_length", length});
    values.push_back({"fibre_" + std::to_string(k) + "_strain", strain});
  }
  return {scene_of(std::move(e)),
          series_of("muscle/fibres", f.subject + "/" + f.muscle, f.header, receive_ns, std::move(values))};
}

}  // namespace msk::recorder
