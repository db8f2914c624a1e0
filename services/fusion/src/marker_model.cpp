#include <fusion/marker_model.hpp>

#include <geometry/closest_point.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace msk::fusion {

const TrackedRegion* MarkerModel::find(const std::string& name) const {
  for (const auto& r : regions)
    if (r.region == name) return &r;
  return nullptr;
}

TrackedRegion* MarkerModel::find(const std::string& name) {
  for (auto& r : regions)
    if (r.region == name) return &r;
  return nullptr;
}

size_t MarkerModel::marker_count() const {
  size_t n = 0;
  for (const auto& r : regions) n += r.markers.size();
  return n;
}

namespace {

struct LandmarkRef {
  const model::Region* region = nullptr;
  const model::Landmark* landmark = nullptr;
};

// The landmark named `name`: motion landmarks first, then (if allowed) anatomical ones.
LandmarkRef find_landmark(const model::PatientModel& m, const std::string& name, bool anatomical) {
  for (int pass = 0; pass < (anatomical ? 2 : 1); ++pass)
    for (const auto& r : m.regions)
      for (const auto& l : r.landmarks)
        if (l.name == name && l.motion_landmark == (pass == 0)) return {&r, &l};
  return {};
}

// The landmark moved `offset` outward from the nearest bone surface of its region. A marker set
// has a few skin markers and a bone many triangles: visiting each triangle once per marker
// costs a fraction of building a tree over them.
Eigen::Vector3d skin_position(const model::PatientModel& m, const model::Region& region, const model::Landmark& l,
                              double offset) {
  geometry::ClosestPoint best{.distance = std::numeric_limits<double>::infinity()};
  const model::MeshPart* part = nullptr;
  for (const auto& mesh : m.meshes) {
    if (mesh.kind != model::PartKind::bone || mesh.region != region.name) continue;
    const auto c = geometry::closest_point(mesh.mesh, l.position);
    if (c.distance < best.distance) best = c, part = &mesh;
  }
  if (!part)
    throw std::invalid_argument("skin offset of " + l.name + ": region " + region.name + " has no bone surface");
  Eigen::Vector3d n;
  if (best.distance > 1e-3) {
    n = (l.position - best.point) / best.distance;
  } else {
    // On the surface: the triangle's outward normal (the meshes are outward oriented).
    const auto& v = part->mesh.vertices;
    const auto t = part->mesh.triangles.row(best.triangle);
    const Eigen::Vector3d p0 = v.row(t(0)), p1 = v.row(t(1)), p2 = v.row(t(2));
    n = (p1 - p0).cross(p2 - p0).normalized();
  }
  return l.position + offset * n;
}

}  // namespace

MarkerModel make_marker_model(const model::PatientModel& model, std::span<const std::string> marker_names,
                              const MarkerModelOptions& options) {
  const std::set<std::string> stream(marker_names.begin(), marker_names.end());
  std::map<std::string, const MarkerAssignment*> assigned;
  for (const auto& a : options.assignments) {
    if (!find_landmark(model, a.landmark, true).landmark)
      throw std::invalid_argument("marker assignment " + a.marker + " -> " + a.landmark + ": model '" + model.subject +
                                  "' has no landmark " + a.landmark);
    if (!(a.weight > 0) || !std::isfinite(a.weight))
      throw std::invalid_argument("marker assignment " + a.marker + ": weight must be positive");
    if (!(a.skin_offset_m >= 0) || !std::isfinite(a.skin_offset_m))
      throw std::invalid_argument("marker assignment " + a.marker + ": skin offset must be finite and >= 0");
    assigned[a.marker] = &a;
  }
  for (const auto& [name, w] : options.weights)
    if (!(w > 0) || !std::isfinite(w)) throw std::invalid_argument("marker weight " + name + " must be positive");

  MarkerModel out;
  for (const auto& r : model.regions) out.regions.push_back({.region = r.name});
  std::set<std::string> taken;
  for (const auto& marker : marker_names) {
    const auto a = assigned.find(marker);
    const std::string landmark = a != assigned.end() ? a->second->landmark : marker;
    const LandmarkRef ref = find_landmark(model, landmark, options.include_anatomical || a != assigned.end());
    if (!ref.landmark) continue;
    if (!taken.insert(marker).second) throw std::invalid_argument("marker " + marker + " appears twice in the stream");
    double weight = a != assigned.end() ? a->second->weight : 1.0;
    if (const auto w = options.weights.find(marker); w != options.weights.end()) weight = w->second;
    const double offset = a != assigned.end() ? a->second->skin_offset_m : 0.0;
    const Eigen::Vector3d at =
        offset > 0 ? skin_position(model, *ref.region, *ref.landmark, offset) : ref.landmark->position;
    out.find(ref.region->name)->markers.push_back({marker, at, weight});
  }
  for (const auto& [name, w] : options.weights)
    if (!stream.count(name)) throw std::invalid_argument("marker weight given for " + name + ", not in the stream");
  return out;
}

}  // namespace msk::fusion
