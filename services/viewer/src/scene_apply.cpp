// Scene::apply: each per-frame sample checked against the model and turned into its item.
#include "scene_item.hpp"

#include <bus/topics.hpp>

#include <algorithm>
#include <cmath>

namespace msk::viewer {

namespace {

using nlohmann::json;

const char* quality_name(msk::wire::PoseQuality q) {
  switch (q) {
    case msk::wire::PoseQuality::POSE_GOOD:
      return "good";
    case msk::wire::PoseQuality::POSE_DEGRADED:
      return "degraded";
    case msk::wire::PoseQuality::POSE_UNSOLVED:
      return "unsolved";
  }
  return "unknown";
}

template <class Range>
bool all_finite(const Range& values) {
  for (const auto v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

InputError bad(const std::string& name, const std::string& why) {
  return InputError(InputProblem::bad_sample, name + ": " + why);
}

/// The item of a sample's header: its frame index and source stamp.
Scene::Item item_of(const msk::wire::FrameHeader& h) {
  Scene::Item item;
  item.frame = h.frame_index;
  item.source_stamp_ms = stamp_ms(h.source_stamp_ns);
  item.meta = {{"frame", item.frame}, {"source_stamp_ms", item.source_stamp_ms}};
  return item;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

}  // namespace

void Scene::check_muscle(const char* topic, const std::string& muscle, const msk::wire::FrameHeader& header) const {
  if (!model_->find_muscle(muscle))
    throw InputError(InputProblem::unknown_muscle, std::string(topic) + " sample of frame " +
                                                       std::to_string(header.frame_index) +
                                                       ": the model has no muscle " + quoted(muscle));
}

void Scene::apply(const msk::wire::RegionPoses& poses) {
  std::lock_guard lock(mutex_);
  const char* topic = bus::topics::regions;
  check_header(topic, poses.subject, "", poses.header);
  const auto name = std::string(topic) + " sample of frame " + std::to_string(poses.header.frame_index);
  Item item = item_of(poses.header);
  json regions = json::array();
  for (const auto& p : poses.poses) {
    if (!model_->find_region(p.region)) continue;  // a pose of another model's region: nothing to draw it on
    if (!all_finite(p.transform.q) || !all_finite(p.transform.t) || !std::isfinite(p.residual_rms))
      throw bad(name, "region " + quoted(p.region) + " has a non-finite pose");
    regions.push_back({{"name", p.region},
                       {"q", p.transform.q},
                       {"t", p.transform.t},
                       {"quality", quality_name(p.quality)},
                       {"residual_rms", p.residual_rms}});
  }
  item.meta["regions"] = std::move(regions);
  store("poses", std::move(item));
}

void Scene::apply(const msk::wire::JointCentres& joints) {
  std::lock_guard lock(mutex_);
  const char* topic = bus::topics::joints;
  check_header(topic, joints.subject, "", joints.header);
  const auto name = std::string(topic) + " sample of frame " + std::to_string(joints.header.frame_index);
  Item item = item_of(joints.header);
  json list = json::array();
  for (const auto& j : joints.joints) {
    if (!all_finite(j.coordinates)) throw bad(name, "joint " + quoted(j.joint) + " has a non-finite coordinate");
    list.push_back({{"name", j.joint}, {"coordinates", j.coordinates}});
  }
  item.meta["joints"] = std::move(list);
  store("joints", std::move(item));
}

void Scene::apply(const msk::wire::MarkerFrame& markers) {
  std::lock_guard lock(mutex_);
  const char* topic = bus::topics::markers;
  const auto name = std::string(topic) + " sample of frame " + std::to_string(markers.header.frame_index);
  // Raw mocap: it knows no model (revision 0, a subject of its own), so only its count is
  // checked, against the trial's marker set.
  if (!model_) throw InputError(InputProblem::no_model, name + ": no model yet");
  if (markers.positions.size() != 3 * markers.valid.size())
    throw bad(name, std::to_string(markers.positions.size()) + " position values for " +
                        std::to_string(markers.valid.size()) + " markers");
  if (!marker_names_.empty() && markers.valid.size() != marker_names_.size())
    throw bad(name, std::to_string(markers.valid.size()) + " markers, the marker set names " +
                        std::to_string(marker_names_.size()));
  // An occluded marker's position is meaningless (often NaN): sent as 0 with valid 0.
  std::vector<float> positions = markers.positions;
  std::vector<bool> valid = markers.valid;
  for (size_t i = 0; i < valid.size(); ++i) {
    valid[i] = valid[i] && all_finite(std::span<const float>(markers.positions.data() + 3 * i, 3));
    if (!valid[i]) std::fill_n(positions.begin() + static_cast<std::ptrdiff_t>(3 * i), 3, 0.0f);
  }
  Item item = item_of(markers.header);
  item.arrays.emplace_back(json::json_pointer("/positions"), float_array(positions));
  item.arrays.emplace_back(json::json_pointer("/valid"), flag_array(valid));
  store("markers", std::move(item));
}

void Scene::apply(const msk::wire::LineOfActionPaths& lines) {
  std::lock_guard lock(mutex_);
  const char* topic = bus::topics::lines;
  const auto what = "of " + quoted(lines.muscle);
  check_header(topic, lines.subject, what, lines.header);
  check_muscle(topic, lines.muscle, lines.header);
  const auto name = std::string(topic) + " sample " + what + " frame " + std::to_string(lines.header.frame_index);
  Item item = item_of(lines.header);
  item.meta["muscle"] = lines.muscle;
  json list = json::array();
  for (size_t i = 0; i < lines.lines.size(); ++i) {
    const auto& l = lines.lines[i];
    std::vector<double> xyz;
    xyz.reserve(3 * l.points.size());
    for (const auto& p : l.points) xyz.insert(xyz.end(), {p.x, p.y, p.z});
    if (!all_finite(xyz) || !std::isfinite(l.length)) throw bad(name, "line " + quoted(l.name) + " is not finite");
    list.push_back({{"name", l.name}, {"length", l.length}, {"wrapped", l.wrapped}});
    item.arrays.emplace_back(json::json_pointer("/lines/" + std::to_string(i) + "/points"), float_array(xyz));
  }
  item.meta["lines"] = std::move(list);
  store("lines/" + lines.muscle, std::move(item));
}

void Scene::apply(const msk::wire::DeformedMesh& mesh) {
  std::lock_guard lock(mutex_);
  const char* topic = bus::topics::meshes;
  const auto what = "of " + quoted(mesh.muscle);
  check_header(topic, mesh.subject, what, mesh.header);
  const auto& part = muscle_mesh(topic, mesh.muscle, what);
  const auto name = std::string(topic) + " sample " + what + " frame " + std::to_string(mesh.header.frame_index);
  const auto expected = 3 * static_cast<size_t>(part.mesh.vertex_count());
  if (mesh.vertices.size() != expected)
    throw bad(name, std::to_string(mesh.vertices.size()) + " vertex values, the muscle's mesh has " +
                        std::to_string(expected / 3) + " vertices");
  if (!all_finite(mesh.vertices)) throw bad(name, "a vertex is not finite");
  Item item = item_of(mesh.header);
  const auto& d = mesh.diagnostics;
  item.meta.update({{"muscle", mesh.muscle},
                    {"volume_error_percent", std::isfinite(d.volume_error_percent) ? d.volume_error_percent : 0.0},
                    {"penetrating_vertices", d.penetrating_vertices}});
  item.arrays.emplace_back(json::json_pointer("/vertices"), float_array(mesh.vertices));
  store("meshes/" + mesh.muscle, std::move(item));
}

void Scene::apply(const msk::wire::FibreSet& fibres) {
  std::lock_guard lock(mutex_);
  const char* topic = bus::topics::fibres;
  const auto what = "of " + quoted(fibres.muscle);
  check_header(topic, fibres.subject, what, fibres.header);
  check_muscle(topic, fibres.muscle, fibres.header);
  const auto name = std::string(topic) + " sample " + what + " frame " + std::to_string(fibres.header.frame_index);
  const uint64_t n = fibres.fibre_count, m = fibres.segment_count;
  if (fibres.points.size() != n * (m + 1) * 3)
    throw bad(name, std::to_string(fibres.points.size()) + " point values for " + std::to_string(n) + " fibres of " +
                        std::to_string(m) + " segments");
  if (fibres.lengths.size() != n || fibres.rest_lengths.size() != n)
    throw bad(name, std::to_string(fibres.lengths.size()) + " lengths and " +
                        std::to_string(fibres.rest_lengths.size()) + " rest lengths for " + std::to_string(n) +
                        " fibres");
  if (!all_finite(fibres.points) || !all_finite(fibres.lengths) || !all_finite(fibres.rest_lengths))
    throw bad(name, "a point or length is not finite");
  Item item = item_of(fibres.header);
  item.meta.update({{"muscle", fibres.muscle}, {"fibre_count", n}, {"segment_count", m}});
  item.arrays.emplace_back(json::json_pointer("/points"), float_array(fibres.points));
  item.arrays.emplace_back(json::json_pointer("/lengths"), float_array(fibres.lengths));
  item.arrays.emplace_back(json::json_pointer("/rest_lengths"), float_array(fibres.rest_lengths));
  store("fibres/" + fibres.muscle, std::move(item));
}

}  // namespace msk::viewer
