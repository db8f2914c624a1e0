// OpenSim functions and forward kinematics (see atlas/osim_patient.hpp).
#include <atlas/osim_patient.hpp>

#include "osim_patient_internal.hpp"

#include <kinematics/function.hpp>
#include <model/errors.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>

namespace msk::atlas {

using model::ModelError;
using Vec3 = Eigen::Vector3d;

double evaluate_osim_function(const io::osim::Function& f, double x) {
  try {
    return kinematics::Function(f).value(x);
  } catch (const kinematics::KinematicsError& e) {
    throw ModelError(e.what());
  }
}

std::map<std::string, double> osim_coordinate_values(const io::OsimModel& osim,
                                                     const std::map<std::string, double>& overrides) {
  std::map<std::string, double> out;
  for (const auto& j : osim.joints)
    for (const auto& c : j.coordinates) out[c.name] = c.default_value;
  for (const auto& [name, value] : overrides) {
    const auto it = out.find(name);
    if (it == out.end()) throw ModelError("osim model '" + osim.name + "': no coordinate named '" + name + "'");
    if (!std::isfinite(value)) throw ModelError("osim coordinate '" + name + "': the pose value is not finite");
    it->second = value;
  }
  return out;
}

namespace detail {

std::vector<OsimAxis> joint_axes(const io::osim::Joint& j) {
  const std::string where = "osim joint '" + j.name + "' (" + j.type + ")";
  auto coordinate = [&](size_t i) {
    if (i >= j.coordinates.size())
      throw ModelError(where + ": has " + std::to_string(j.coordinates.size()) + " coordinates, needs " +
                       std::to_string(i + 1));
    return j.coordinates[i].name;
  };
  const io::osim::Function identity{.type = io::osim::FunctionType::linear_function, .coefficients = {1.0, 0.0}};
  auto rot = [&](size_t i, const Vec3& axis) { return OsimAxis{true, axis, coordinate(i), identity}; };
  auto trans = [&](size_t i, const Vec3& axis) { return OsimAxis{false, axis, coordinate(i), identity}; };
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), z = Vec3::UnitZ();
  if (j.type == "WeldJoint") return {};
  if (j.type == "PinJoint") return {rot(0, z)};
  if (j.type == "SliderJoint") return {trans(0, x)};
  if (j.type == "UniversalJoint") return {rot(0, x), rot(1, y)};
  if (j.type == "BallJoint" || j.type == "GimbalJoint") return {rot(0, x), rot(1, y), rot(2, z)};
  if (j.type == "PlanarJoint") return {rot(0, z), trans(1, x), trans(2, y)};
  if (j.type == "FreeJoint") return {rot(0, x), rot(1, y), rot(2, z), trans(3, x), trans(4, y), trans(5, z)};
  if (j.type != "CustomJoint")
    throw ModelError(where +
                     ": unsupported joint class (Custom, Pin, Weld, Ball, Gimbal, Universal, Free, Slider "
                     "and Planar joints are)");
  std::vector<OsimAxis> out;
  for (size_t i = 0; i < 6; ++i) {
    const auto& t = j.spatial_transform[i];
    const std::string name = i < 3 ? "rotation" + std::to_string(i + 1) : "translation" + std::to_string(i - 2);
    if (t.coordinates.size() > 1)
      throw ModelError(where + ": " + name + " is driven by " + std::to_string(t.coordinates.size()) +
                       " coordinates (one is supported)");
    if (t.function.type == io::osim::FunctionType::unsupported)
      throw ModelError(where + ": " + name + " has an unsupported function class '" + t.function.class_name + "'");
    if (t.axis.norm() < 1e-12) throw ModelError(where + ": " + name + " has a zero axis");
    out.push_back({i < 3, t.axis.normalized(), t.coordinates.empty() ? std::string() : t.coordinates[0], t.function});
  }
  return out;
}

double axis_value(const OsimAxis& a, const std::map<std::string, double>& values, const std::string& joint) {
  if (a.coordinate.empty()) return evaluate_osim_function(a.function, 0.0);
  const auto it = values.find(a.coordinate);
  if (it == values.end())
    throw ModelError("osim joint '" + joint + "': no value for coordinate '" + a.coordinate + "'");
  return evaluate_osim_function(a.function, it->second);
}

model::Pose joint_frame(const Vec3& location, const Vec3& orientation) {
  return {Eigen::Quaterniond(io::osim::rotation_xyz(orientation)).normalized(), location};
}

}  // namespace detail

model::Pose osim_joint_transform(const io::osim::Joint& joint, const std::map<std::string, double>& values) {
  std::map<std::string, double> all = values;
  for (const auto& c : joint.coordinates) all.emplace(c.name, c.default_value);
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  Vec3 p = Vec3::Zero();
  for (const auto& a : detail::joint_axes(joint)) {
    const double v = detail::axis_value(a, all, joint.name);
    if (a.rotation)
      r = r * Eigen::Quaterniond(Eigen::AngleAxisd(v, a.axis));
    else
      p += v * a.axis;
  }
  return {r.normalized(), p};
}

std::map<std::string, model::Pose> osim_body_poses(const io::OsimModel& osim,
                                                   const std::map<std::string, double>& values) {
  std::map<std::string, model::Pose> out{{osim.ground.name, model::Pose{}}};
  // Resolves a body after its parent chain; `chain` detects cycles.
  std::vector<std::string> chain;
  std::function<const model::Pose&(const std::string&)> resolve = [&](const std::string& body) -> const model::Pose& {
    if (const auto it = out.find(body); it != out.end()) return it->second;
    const io::osim::Joint* j = osim.joint_of_child(body);
    if (j == nullptr) throw ModelError("osim body '" + body + "': no joint connects it to the model");
    if (j->reverse) throw ModelError("osim joint '" + j->name + "': reversed joints are not supported");
    if (std::find(chain.begin(), chain.end(), body) != chain.end())
      throw ModelError("osim joint '" + j->name + "': the joints form a cycle through body '" + body + "'");
    chain.push_back(body);
    const model::Pose parent = resolve(j->parent_body);
    chain.pop_back();
    const model::Pose pose = parent * detail::joint_frame(j->location_in_parent, j->orientation_in_parent) *
                             osim_joint_transform(*j, values) *
                             detail::joint_frame(j->location_in_child, j->orientation_in_child).inverse();
    return out.emplace(body, pose).first->second;
  };
  for (const auto& b : osim.bodies) (void)resolve(b.name);
  return out;
}

}  // namespace msk::atlas
