// Muscle definitions to and from the wire (split from wire_conversion.cpp by concern).
#include <model/wire_conversion.hpp>

#include "wire_common.hpp"

#include <string>

namespace msk::model {
namespace wire = msk::wire;
namespace {

using detail::vec;

std::vector<wire::Landmark> area(const std::vector<Landmark>& in) { return detail::landmarks(in); }
std::vector<Landmark> area(const std::vector<wire::Landmark>& in, const std::string& where) {
  return detail::landmarks(in, where);
}

}  // namespace

wire::MuscleDefinition to_wire(const Muscle& mu, const PatientModel& m) {
  wire::MuscleDefinition w{.subject = m.subject, .muscle = mu.name, .revision = m.revision, .mesh_part = mu.mesh_part,
                           .origin_region = mu.origin_region, .insertion_region = mu.insertion_region,
                           .origin_area = area(mu.origin_area), .insertion_area = area(mu.insertion_area),
                           .fibre_template = static_cast<wire::FibreTemplate>(mu.fibre_template),
                           .fibre_count = mu.fibre_count, .fibre_segments = mu.fibre_segments};
  for (const auto& line : mu.lines) {
    wire::LineOfActionDef l{.name = line.name, .obstacles = line.obstacles};
    for (const auto& p : line.points)
      l.points.push_back({p.region, vec(p.position), p.coordinate, p.range_min, p.range_max});
    w.lines.push_back(std::move(l));
  }
  for (const auto& o : mu.obstacles) {
    const auto& q = o.placement.rotation;
    const auto& t = o.placement.translation;
    w.obstacles.push_back({.name = o.name, .region = o.region, .shape = static_cast<wire::ObstacleShape>(o.shape),
                           .placement = {{q.w(), q.x(), q.y(), q.z()}, {t.x(), t.y(), t.z()}},
                           .radii = {o.radii.x(), o.radii.y(), o.radii.z()}, .quadrant = o.quadrant});
  }
  return w;
}

Muscle from_wire(const wire::MuscleDefinition& w) {
  const std::string where = "muscle '" + w.muscle + "'";
  if (static_cast<uint32_t>(w.fibre_template) > 3) throw ModelError(where + ": unknown fibre template");
  Muscle mu{.name = w.muscle, .mesh_part = w.mesh_part, .origin_region = w.origin_region,
            .insertion_region = w.insertion_region, .origin_area = area(w.origin_area, where),
            .insertion_area = area(w.insertion_area, where),
            .fibre_template = static_cast<FibreTemplate>(w.fibre_template), .fibre_count = w.fibre_count,
            .fibre_segments = w.fibre_segments};
  for (const auto& l : w.lines) {
    LineOfAction line{.name = l.name, .obstacles = l.obstacles};
    if (l.points.size() < 2) throw ModelError(where + ": line " + l.name + " has fewer than 2 points");
    for (const auto& p : l.points)
      line.points.push_back({p.region, vec(p.position, where), p.coordinate, p.range_min, p.range_max});
    mu.lines.push_back(std::move(line));
  }
  for (const auto& o : w.obstacles) {
    if (static_cast<uint32_t>(o.shape) > 3) throw ModelError(where + ": obstacle " + o.name + " has an unknown shape");
    Eigen::Quaterniond q(o.placement.q[0], o.placement.q[1], o.placement.q[2], o.placement.q[3]);
    const Eigen::Vector3d t(o.placement.t[0], o.placement.t[1], o.placement.t[2]);
    const Eigen::Vector3d radii(o.radii[0], o.radii[1], o.radii[2]);
    if (!q.coeffs().allFinite() || q.norm() < 1e-9 || !t.allFinite() || !radii.allFinite())
      throw ModelError(where + ": obstacle " + o.name + " has a non-finite placement or size");
    mu.obstacles.push_back({.name = o.name, .region = o.region, .shape = static_cast<ObstacleShape>(o.shape),
                            .placement = {q.normalized(), t}, .radii = radii, .quadrant = o.quadrant});
  }
  return mu;
}

}  // namespace msk::model
