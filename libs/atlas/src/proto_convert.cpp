#include "proto_convert.hpp"

namespace msk::atlas::detail {

Eigen::Vector3d from_proto(const msk::atlas::Vec3& v) { return {v.x(), v.y(), v.z()}; }

void to_proto(const Eigen::Vector3d& v, msk::atlas::Vec3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

model::Pose from_proto(const msk::atlas::Pose& p) {
  Eigen::Quaterniond q(p.qw(), p.qx(), p.qy(), p.qz());
  // An unset pose (all zero) is the identity.
  if (q.norm() == 0.0) q = Eigen::Quaterniond::Identity();
  return {q.normalized(), from_proto(p.t())};
}

void to_proto(const model::Pose& p, msk::atlas::Pose* out) {
  out->set_qw(p.rotation.w());
  out->set_qx(p.rotation.x());
  out->set_qy(p.rotation.y());
  out->set_qz(p.rotation.z());
  to_proto(p.translation, out->mutable_t());
}

model::Landmark from_proto(const msk::atlas::Landmark& l) {
  return {l.name(), from_proto(l.position()), l.motion_landmark()};
}

void to_proto(const model::Landmark& l, msk::atlas::Landmark* out) {
  out->set_name(l.name);
  to_proto(l.position, out->mutable_position());
  out->set_motion_landmark(l.motion_landmark);
}

model::LineOfAction from_proto(const msk::atlas::LineOfAction& l) {
  model::LineOfAction out{.name = l.name(), .obstacles = {l.obstacles().begin(), l.obstacles().end()}};
  for (const auto& p : l.points())
    out.points.push_back({p.region(), from_proto(p.position()), p.coordinate(), p.range_min(), p.range_max()});
  return out;
}

void to_proto(const model::LineOfAction& l, msk::atlas::LineOfAction* out) {
  out->set_name(l.name);
  for (const auto& o : l.obstacles) out->add_obstacles(o);
  for (const auto& p : l.points) {
    auto* pp = out->add_points();
    pp->set_region(p.region);
    to_proto(p.position, pp->mutable_position());
    pp->set_coordinate(p.coordinate);
    pp->set_range_min(p.range_min);
    pp->set_range_max(p.range_max);
  }
}

model::Obstacle from_proto(const msk::atlas::Obstacle& o) {
  return {.name = o.name(),
          .region = o.region(),
          .shape = static_cast<model::ObstacleShape>(o.shape()),
          .placement = from_proto(o.placement()),
          .radii = from_proto(o.radii()),
          .quadrant = o.quadrant()};
}

void to_proto(const model::Obstacle& o, msk::atlas::Obstacle* out) {
  out->set_name(o.name);
  out->set_region(o.region);
  out->set_shape(static_cast<msk::atlas::ObstacleShape>(o.shape));
  to_proto(o.placement, out->mutable_placement());
  to_proto(o.radii, out->mutable_radii());
  out->set_quadrant(o.quadrant);
}

model::Joint from_proto(const msk::atlas::Joint& j) {
  model::Joint out{.name = j.name(),
                   .kind = static_cast<model::JointKind>(j.kind()),
                   .parent_region = j.parent_region(),
                   .child_region = j.child_region(),
                   .centre = from_proto(j.centre())};
  for (const auto& c : j.coordinates())
    out.coordinates.push_back({c.name(), from_proto(c.axis()), c.range_min(), c.range_max(), c.rest_value()});
  return out;
}

void to_proto(const model::Joint& j, msk::atlas::Joint* out) {
  out->set_name(j.name);
  out->set_kind(static_cast<msk::atlas::JointKind>(j.kind));
  out->set_parent_region(j.parent_region);
  out->set_child_region(j.child_region);
  to_proto(j.centre, out->mutable_centre());
  for (const auto& c : j.coordinates) {
    auto* pc = out->add_coordinates();
    pc->set_name(c.name);
    to_proto(c.axis, pc->mutable_axis());
    pc->set_range_min(c.range_min);
    pc->set_range_max(c.range_max);
    pc->set_rest_value(c.rest_value);
  }
}

model::Muscle from_proto(const msk::atlas::Muscle& m) {
  model::Muscle out{.name = m.name(),
                    .mesh_part = m.mesh_part(),
                    .origin_region = m.origin_region(),
                    .insertion_region = m.insertion_region(),
                    .fibre_template = static_cast<model::FibreTemplate>(m.fibre_template()),
                    .fibre_count = m.fibre_count(),
                    .fibre_segments = m.fibre_segments()};
  for (const auto& l : m.origin_area()) out.origin_area.push_back(from_proto(l));
  for (const auto& l : m.insertion_area()) out.insertion_area.push_back(from_proto(l));
  for (const auto& l : m.lines()) out.lines.push_back(from_proto(l));
  for (const auto& o : m.obstacles()) out.obstacles.push_back(from_proto(o));
  return out;
}

void to_proto(const model::Muscle& m, msk::atlas::Muscle* out) {
  out->set_name(m.name);
  out->set_mesh_part(m.mesh_part);
  out->set_origin_region(m.origin_region);
  out->set_insertion_region(m.insertion_region);
  for (const auto& l : m.origin_area) to_proto(l, out->add_origin_area());
  for (const auto& l : m.insertion_area) to_proto(l, out->add_insertion_area());
  for (const auto& l : m.lines) to_proto(l, out->add_lines());
  for (const auto& o : m.obstacles) to_proto(o, out->add_obstacles());
  out->set_fibre_template(static_cast<msk::atlas::FibreTemplate>(m.fibre_template));
  out->set_fibre_count(m.fibre_count);
  out->set_fibre_segments(m.fibre_segments);
}

}  // namespace msk::atlas::detail
