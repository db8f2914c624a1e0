// The manifest resolver: manifest + data root → patient model.
#include <atlas/manifest.hpp>
#include <geometry/repair.hpp>
#include <io/error.hpp>
#include <io/mesh_file.hpp>
#include <io/nms.hpp>

#include "manifest_internal.hpp"
#include "osim_source.hpp"
#include "proto_convert.hpp"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <optional>

namespace msk::atlas {
namespace {

namespace fs = std::filesystem;
using model::ModelError;

class Resolver {
 public:
  Resolver(const msk::atlas::Manifest& manifest, fs::path base, const ResolveOptions& options)
      : manifest_(manifest), base_(std::move(base)), options_(options) {
    if (options_.data_root.empty())
      if (const char* env = std::getenv("MSK_DATA_ROOT"); env != nullptr) options_.data_root = env;
    unit_m_ = manifest.mesh_length_unit_m() == 0 ? 1.0 : manifest.mesh_length_unit_m();
    if (!(unit_m_ > 0)) throw ModelError("mesh_length_unit_m must be positive");
  }

  model::PatientModel run() {
    model::PatientModel m{.subject = manifest_.subject()};
    for (const auto& r : manifest_.regions())
      m.regions.push_back({.name = r.name(), .parent = r.parent(), .rest_pose = detail::from_proto(r.rest_pose())});
    for (const auto& p : manifest_.parts()) m.meshes.push_back(part(p, m));
    for (const auto& source : manifest_.landmarks()) add_landmarks(source, m);
    for (const auto& j : manifest_.joints()) m.joints.push_back(joint(j, m));
    for (const auto& mu : manifest_.muscles()) m.muscles.push_back(muscle(mu, m));
    return m;
  }

 private:
  fs::path locate(const std::string& file) const {
    const fs::path f(file);
    if (f.is_absolute()) {
      if (fs::exists(f)) return f;
    } else {
      if (!options_.data_root.empty() && fs::exists(options_.data_root / f)) return options_.data_root / f;
      if (fs::exists(base_ / f)) return base_ / f;
    }
    throw io::IoError("file '" + file + "' not found under the data root '" + options_.data_root.string() +
                      "' (--data-root or MSK_DATA_ROOT) nor beside the manifest in '" + base_.string() + "'");
  }

  const io::NmsProject& nms() {
    if (!nms_) {
      if (manifest_.nms_file().empty()) throw ModelError("a landmark cloud is named but the manifest has no nms_file");
      nms_ = io::read_nms(locate(manifest_.nms_file()));
    }
    return *nms_;
  }

  const io::OsimModel& osim() {
    if (!osim_) {
      if (manifest_.osim_file().empty()) throw ModelError("an .osim item is named but the manifest has no osim_file");
      osim_ = io::read_osim(locate(manifest_.osim_file()));
      frames_ = std::make_unique<detail::OsimFrames>(*osim_, unit_m_);
    }
    return *osim_;
  }

  const detail::OsimFrames& frames() {
    (void)osim();
    return *frames_;
  }

  static model::Region& region(model::PatientModel& m, const std::string& name, const std::string& user) {
    for (auto& r : m.regions)
      if (r.name == name) return r;
    throw ModelError(user + ": no region named '" + name + "' in the manifest");
  }

  model::MeshPart part(const msk::atlas::Part& p, model::PatientModel& m) {
    if (p.files().empty()) throw ModelError("part '" + p.name() + "' names no file");
    (void)region(m, p.region(), "part '" + p.name() + "'");
    model::MeshPart out{.name = p.name(), .kind = static_cast<model::PartKind>(p.kind()), .region = p.region()};
    for (const auto& file : p.files()) append(out.mesh, io::read_mesh(locate(file), {.length_unit_m = unit_m_}).mesh);
    if (options_.repair_meshes) (void)geometry::repair(out.mesh);
    return out;
  }

  // Merging files into one part: the second file's indices follow the first's vertices.
  static void append(geometry::TriangleMesh& into, const geometry::TriangleMesh& more) {
    const auto v0 = into.vertex_count();
    const auto t0 = into.triangle_count();
    into.vertices.conservativeResize(v0 + more.vertex_count(), 3);
    into.vertices.bottomRows(more.vertex_count()) = more.vertices;
    into.triangles.conservativeResize(t0 + more.triangle_count(), 3);
    into.triangles.bottomRows(more.triangle_count()) = more.triangles.array() + static_cast<int32_t>(v0);
  }

  std::vector<model::Landmark> cloud(const std::string& name) {
    std::vector<io::nms::Landmark> raw;
    try {
      raw = nms().landmarks(name);
    } catch (const std::out_of_range&) {
      throw ModelError("the .nms has no landmark cloud named '" + name + "'");
    }
    std::vector<model::Landmark> out;
    for (const auto& l : raw) out.push_back({.name = l.name, .position = l.position_mm * unit_m_});
    return out;
  }

  void add_landmarks(const msk::atlas::LandmarkSource& s, model::PatientModel& m) {
    model::Region& r = region(m, s.region(), "landmark source");
    std::vector<model::Landmark> found;
    if (s.has_nms_cloud()) found = cloud(s.nms_cloud());
    if (s.has_osim_body_markers()) found = detail::osim_markers(osim(), frames(), s.osim_body_markers());
    for (const auto& l : s.inline_landmarks()) found.push_back(detail::from_proto(l));
    for (const auto& wanted : s.only())
      if (std::none_of(found.begin(), found.end(), [&](const auto& l) { return l.name == wanted; }))
        throw ModelError("landmark source for region '" + s.region() + "': no landmark named '" + wanted + "'");
    for (auto& l : found) {
      if (!s.only().empty() && std::find(s.only().begin(), s.only().end(), l.name) == s.only().end()) continue;
      l.motion_landmark = l.motion_landmark || s.motion_landmarks();
      r.landmarks.push_back(std::move(l));
    }
  }

  static const model::Landmark& landmark(const model::PatientModel& m, const std::string& name,
                                         const std::string& user) {
    for (const auto& r : m.regions)
      for (const auto& l : r.landmarks)
        if (l.name == name) return l;
    throw ModelError(user + ": no landmark named '" + name + "'");
  }

  model::Joint joint(const msk::atlas::Joint& j, model::PatientModel& m) {
    const std::string user = "joint '" + j.name() + "'";
    model::Joint out = detail::from_proto(j);
    if (!j.osim_joint().empty()) {
      model::Joint from_osim = detail::osim_joint(osim(), frames(), j.osim_joint());
      out.kind = from_osim.kind;
      if (j.coordinates().empty()) out.coordinates = from_osim.coordinates;
      if (!j.has_centre() && !j.has_centre_landmark()) out.centre = from_osim.centre;
      if (out.parent_region.empty()) out.parent_region = from_osim.parent_region;
      if (out.child_region.empty()) out.child_region = from_osim.child_region;
    } else if (!j.has_centre() && !j.has_centre_landmark()) {
      throw ModelError(user + ": give a centre, a centre_landmark or an osim_joint");
    }
    if (j.has_centre_landmark()) out.centre = landmark(m, j.centre_landmark(), user).position;
    (void)region(m, out.parent_region, user);
    (void)region(m, out.child_region, user);
    return out;
  }

  model::Muscle muscle(const msk::atlas::Muscle& mu, model::PatientModel& m) {
    const std::string user = "muscle '" + mu.name() + "'";
    model::Muscle out = detail::from_proto(mu);  // the inline areas, lines and obstacles
    if (m.find_mesh(mu.mesh_part()) == nullptr) throw ModelError(user + ": no part named '" + mu.mesh_part() + "'");
    (void)region(m, mu.origin_region(), user);
    (void)region(m, mu.insertion_region(), user);
    for (const auto& c : mu.origin_clouds())
      for (auto& l : cloud(c)) out.origin_area.push_back(std::move(l));
    for (const auto& c : mu.insertion_clouds())
      for (auto& l : cloud(c)) out.insertion_area.push_back(std::move(l));
    for (const auto& name : mu.osim_muscles()) {
      out.lines.push_back(detail::osim_line(osim(), frames(), name));
      for (auto& o : detail::osim_obstacles(osim(), frames(), name))
        if (std::none_of(out.obstacles.begin(), out.obstacles.end(), [&](const auto& x) { return x.name == o.name; }))
          out.obstacles.push_back(std::move(o));
    }
    for (const auto& name : mu.line_obstacles()) {
      if (std::none_of(out.obstacles.begin(), out.obstacles.end(), [&](const auto& x) { return x.name == name; }))
        throw ModelError(user + ": line obstacle '" + name + "' is not one of its obstacles");
      for (auto& line : out.lines)
        if (std::find(line.obstacles.begin(), line.obstacles.end(), name) == line.obstacles.end())
          line.obstacles.push_back(name);
    }
    for (const auto& o : out.obstacles) (void)region(m, o.region, user + " obstacle '" + o.name + "'");
    for (const auto& line : out.lines)
      for (const auto& p : line.points) (void)region(m, p.region, user + " line '" + line.name + "'");
    return out;
  }

  const msk::atlas::Manifest& manifest_;
  fs::path base_;
  ResolveOptions options_;
  double unit_m_ = 1.0;
  std::optional<io::NmsProject> nms_;
  std::optional<io::OsimModel> osim_;
  std::unique_ptr<detail::OsimFrames> frames_;
};

}  // namespace

model::PatientModel resolve_manifest_text(const std::string& text, const std::string& name,
                                          const std::filesystem::path& base_directory, const ResolveOptions& options) {
  const msk::atlas::Manifest manifest = detail::parse_manifest(text, name);
  try {
    model::PatientModel m = Resolver(manifest, base_directory, options).run();
    m.source = name;
    return m;
  } catch (const ModelError& e) {
    throw ModelError("manifest " + name + ": " + e.what());
  } catch (const io::IoError& e) {
    throw io::IoError("manifest " + name + ": " + e.what());
  }
}

model::PatientModel resolve_manifest(const std::filesystem::path& path, const ResolveOptions& options) {
  return resolve_manifest_text(read_manifest_text(path), path.string(), path.parent_path(), options);
}

}  // namespace msk::atlas
