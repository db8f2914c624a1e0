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
  try {
    return kinematics::osim_joint_axes(j);
  } catch (const kinematics::KinematicsError& e) {
    throw ModelError(e.what());
  }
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
      r = r * Eigen::Quaterniond(Eigen::AngleAxisd(v, a.direction));
    else
      p += v * a.direction;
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
