#include "osim_source.hpp"

#include <model/errors.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <optional>

namespace msk::atlas::detail {
namespace {

using model::ModelError;
using Vec3 = Eigen::Vector3d;

model::Pose pose_of(const Eigen::Matrix3d& r, const Vec3& t) { return {Eigen::Quaterniond(r).normalized(), t}; }

}  // namespace

OsimFrames::OsimFrames(const io::OsimModel& osim, double mesh_unit_m) {
  frames_[osim.ground.name] = {};
  for (const auto& body : osim.bodies) {
    model::Pose body_to_model;
    if (!body.attached_geometry.empty()) {
      const auto& mesh = body.attached_geometry.front();
      if ((mesh.scale_factors.array() - mesh_unit_m).abs().maxCoeff() > 1e-9 * mesh_unit_m)
        throw ModelError("osim body '" + body.name + "': mesh '" + mesh.mesh_file + "' is scaled by (" +
                         std::to_string(mesh.scale_factors.x()) + ", ...), the atlas meshes by " +
                         std::to_string(mesh_unit_m) + " m per unit: they are not the same surfaces");
      // The mesh sits in the body at (orientation, translation); the model frame is the mesh's.
      body_to_model = pose_of(io::osim::rotation_xyz(mesh.orientation), mesh.translation).inverse();
    }
    frames_[body.name] = body_to_model;
  }
}

const model::Pose& OsimFrames::body_to_model(const std::string& body) const {
  const auto it = frames_.find(body);
  if (it == frames_.end()) throw ModelError("osim: no body named '" + body + "'");
  return it->second;
}

Vec3 OsimFrames::point(const std::string& body, const Vec3& location) const { return body_to_model(body) * location; }

std::vector<model::Landmark> osim_markers(const io::OsimModel& osim, const OsimFrames& frames,
                                          const std::string& body) {
  (void)frames.body_to_model(body);  // names an unknown body
  std::vector<model::Landmark> out;
  for (const auto& m : osim.markers)
    if (m.body == body) out.push_back({.name = m.name, .position = frames.point(body, m.location)});
  return out;
}

namespace {

struct JointAxis {
  std::string coordinate;
  Vec3 axis;  // joint frame
};

bool is_constant_zero(const io::osim::Function& f) {
  return f.type == io::osim::FunctionType::constant && f.value * f.scale == 0.0;
}

bool is_identity_linear(const io::osim::Function& f) {
  return f.type == io::osim::FunctionType::linear_function && f.coefficients.size() == 2 &&
         f.coefficients[0] * f.scale == 1.0 && f.coefficients[1] == 0.0;
}

// The rotation axes of a joint, in the joint frame, each driven one-to-one by a coordinate.
std::vector<JointAxis> rotation_axes(const io::osim::Joint& j) {
  const std::string where = "osim joint '" + j.name + "' (" + j.type + ")";
  auto coordinate = [&](size_t i) {
    if (i >= j.coordinates.size()) throw ModelError(where + ": too few coordinates");
    return j.coordinates[i].name;
  };
  if (j.type == "WeldJoint") return {};
  if (j.type == "PinJoint") return {{coordinate(0), Vec3::UnitZ()}};
  if (j.type == "BallJoint")
    return {{coordinate(0), Vec3::UnitX()}, {coordinate(1), Vec3::UnitY()}, {coordinate(2), Vec3::UnitZ()}};
  if (j.type != "CustomJoint") throw ModelError(where + ": only Custom, Pin, Ball and Weld joints are supported");
  std::vector<JointAxis> out;
  for (size_t i = 0; i < 3; ++i) {
    const auto& t = j.spatial_transform[i];
    if (t.coordinates.empty() && is_constant_zero(t.function)) continue;
    if (t.coordinates.size() != 1 || !is_identity_linear(t.function))
      throw ModelError(where + ": rotation" + std::to_string(i + 1) +
                       " is not one coordinate with slope 1 (coupled coordinates are not supported)");
    out.push_back({t.coordinates[0], t.axis.normalized()});
  }
  for (size_t i = 3; i < 6; ++i) {
    const auto& t = j.spatial_transform[i];
    if (!t.coordinates.empty() || !is_constant_zero(t.function))
      throw ModelError(where + ": translation" + std::to_string(i - 2) +
                       " moves; translating joints are not supported");
  }
  return out;
}

Eigen::Matrix3d rotation_of(const std::vector<JointAxis>& axes, const Eigen::VectorXd& q) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (size_t i = 0; i < axes.size(); ++i)
    r = r * Eigen::AngleAxisd(q[static_cast<Eigen::Index>(i)], axes[i].axis).toRotationMatrix();
  return r;
}

Vec3 rotation_vector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

// Gauss-Newton on log(R(q)^T target) from one start; the converged q, if any.
std::optional<Eigen::VectorXd> solve_from(const std::vector<JointAxis>& axes, const Eigen::Matrix3d& target,
                                          Eigen::VectorXd q) {
  const auto n = static_cast<Eigen::Index>(axes.size());
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Vec3 r = rotation_vector(rotation_of(axes, q).transpose() * target);
    if (r.norm() < 1e-12) return q;
    Eigen::Matrix<double, 3, Eigen::Dynamic> jac(3, n);
    for (Eigen::Index k = 0; k < n; ++k) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(n);
      dq[k] = 1e-7;
      jac.col(k) = (rotation_vector(rotation_of(axes, q + dq).transpose() * target) -
                    rotation_vector(rotation_of(axes, q - dq).transpose() * target)) /
                   2e-7;
    }
    q -= jac.completeOrthogonalDecomposition().solve(r);
  }
  const Vec3 r = rotation_vector(rotation_of(axes, q).transpose() * target);
  if (r.norm() < 1e-9) return q;
  return std::nullopt;
}

double wrap_angle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

// Coordinate values q with R(q) = target, the one with the smallest largest angle.
Eigen::VectorXd rest_values(const std::vector<JointAxis>& axes, const Eigen::Matrix3d& target,
                            const std::string& where) {
  const auto n = static_cast<Eigen::Index>(axes.size());
  std::optional<Eigen::VectorXd> best;
  const int starts = static_cast<int>(std::pow(3, n));
  for (int s = 0; s < starts; ++s) {
    Eigen::VectorXd q0(n);
    for (Eigen::Index k = 0, code = s; k < n; ++k, code /= 3)
      q0[k] = (static_cast<double>(code % 3) - 1) * std::numbers::pi / 2;
    auto q = solve_from(axes, target, q0);
    if (!q) continue;
    for (auto& v : *q) v = wrap_angle(v);
    if (!best || q->cwiseAbs().maxCoeff() < best->cwiseAbs().maxCoeff() - 1e-12) best = q;
  }
  if (!best) throw ModelError(where + ": no coordinate values place the child in its mesh pose");
  return *best;
}

model::JointKind kind_of(size_t rotation_count) {
  if (rotation_count == 0) return model::JointKind::weld;
  if (rotation_count == 1) return model::JointKind::hinge;
  return model::JointKind::ball;
}

}  // namespace

model::Joint osim_joint(const io::OsimModel& osim, const OsimFrames& frames, const std::string& name) {
  const io::osim::Joint* j = osim.find_joint(name);
  if (j == nullptr) throw ModelError("osim: no joint named '" + name + "'");
  const std::string where = "osim joint '" + name + "'";
  const auto axes = rotation_axes(*j);
  // The joint frame as the parent and as the child place it, in the model frame at rest.
  const model::Pose in_parent = frames.body_to_model(j->parent_body) *
                                pose_of(io::osim::rotation_xyz(j->orientation_in_parent), j->location_in_parent);
  const model::Pose in_child = frames.body_to_model(j->child_body) *
                               pose_of(io::osim::rotation_xyz(j->orientation_in_child), j->location_in_child);
  const double gap = (in_parent.translation - in_child.translation).norm();
  if (gap > 1e-4)
    throw ModelError(where + ": its frame origins in parent and child are " + std::to_string(gap * 1e3) +
                     " mm apart at rest (a joint centre must be one point)");
  const Eigen::Matrix3d rp = in_parent.rotation.toRotationMatrix();
  const Eigen::VectorXd rest = rest_values(axes, rp.transpose() * in_child.rotation.toRotationMatrix(), where);
  model::Joint out{.name = name,
                   .kind = kind_of(axes.size()),
                   .parent_region = j->parent_body,
                   .child_region = j->child_body,
                   .centre = in_parent.translation};
  for (size_t i = 0; i < axes.size(); ++i) {
    const io::osim::Coordinate* c = osim.find_coordinate(axes[i].coordinate);
    if (c == nullptr) throw ModelError(where + ": no coordinate named '" + axes[i].coordinate + "'");
    out.coordinates.push_back({.name = c->name,
                               .axis = rp * axes[i].axis,
                               .range_min = c->range[0],
                               .range_max = c->range[1],
                               .rest_value = rest[static_cast<Eigen::Index>(i)]});
  }
  return out;
}

model::LineOfAction osim_line(const io::OsimModel& osim, const OsimFrames& frames, const std::string& name) {
  const io::osim::Muscle* m = osim.find_muscle(name);
  if (m == nullptr) throw ModelError("osim: no muscle named '" + name + "'");
  model::LineOfAction line{.name = name};
  for (const auto& p : m->path_points) {
    if (p.type == io::osim::PathPointType::moving_path_point)
      throw ModelError("osim muscle '" + name + "': point '" + p.name + "' is a MovingPathPoint (not supported)");
    model::PathPoint point{.region = p.body, .position = frames.point(p.body, p.location)};
    if (p.type == io::osim::PathPointType::conditional_path_point) {
      point.coordinate = p.coordinate;
      point.range_min = p.range[0];
      point.range_max = p.range[1];
    }
    line.points.push_back(std::move(point));
  }
  for (const auto& w : m->path_wraps) line.obstacles.push_back(w.wrap_object);
  return line;
}

namespace {

int quadrant_of(const std::string& q) {
  if (q.size() != 2 || (q[0] != '+' && q[0] != '-') || q[1] < 'x' || q[1] > 'z') return 0;
  const int axis = q[1] - 'x' + 1;
  return q[0] == '+' ? axis : -axis;
}

model::Obstacle obstacle_of(const io::osim::WrapObject& w, const std::string& body, const OsimFrames& frames) {
  model::Obstacle o{.name = w.name, .region = body, .quadrant = quadrant_of(w.quadrant)};
  o.placement = frames.body_to_model(body) * pose_of(io::osim::rotation_xyz(w.xyz_body_rotation), w.translation);
  switch (w.type) {
    case io::osim::WrapObjectType::wrap_sphere:
      o.shape = model::ObstacleShape::sphere;
      o.radii = {w.radius, w.radius, w.radius};
      break;
    case io::osim::WrapObjectType::wrap_cylinder:
      o.shape = model::ObstacleShape::cylinder;
      o.radii = {w.radius, w.radius, w.length / 2};
      break;
    case io::osim::WrapObjectType::wrap_ellipsoid:
      o.shape = model::ObstacleShape::ellipsoid;
      o.radii = w.dimensions;
      break;
    case io::osim::WrapObjectType::wrap_torus:
      throw ModelError("osim wrap object '" + w.name + "' is a WrapTorus (no obstacle shape holds it)");
  }
  return o;
}

std::vector<const io::osim::Body*> all_bodies(const io::OsimModel& osim) {
  std::vector<const io::osim::Body*> all{&osim.ground};
  for (const auto& b : osim.bodies) all.push_back(&b);
  return all;
}

}  // namespace

std::vector<model::Obstacle> osim_wrap_obstacles(const io::OsimModel& osim, const OsimFrames& frames,
                                                 const std::string& muscle, const std::string& wrap_object) {
  std::vector<model::Obstacle> out;
  for (const io::osim::Body* body : all_bodies(osim))
    for (const auto& w : body->wrap_objects)
      if (w.name == wrap_object) out.push_back(obstacle_of(w, body->name, frames));
  if (out.empty()) throw ModelError("osim muscle '" + muscle + "': no wrap object named '" + wrap_object + "'");
  return out;
}

std::vector<model::Obstacle> osim_obstacles(const io::OsimModel& osim, const OsimFrames& frames,
                                            const std::string& name) {
  const io::osim::Muscle* m = osim.find_muscle(name);
  if (m == nullptr) throw ModelError("osim: no muscle named '" + name + "'");
  std::vector<model::Obstacle> out;
  for (const auto& wrap : m->path_wraps)
    for (auto& o : osim_wrap_obstacles(osim, frames, name, wrap.wrap_object)) out.push_back(std::move(o));
  return out;
}

}  // namespace msk::atlas::detail
