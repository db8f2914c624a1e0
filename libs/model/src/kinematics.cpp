#include <model/errors.hpp>
#include <model/kinematics.hpp>

#include <cmath>
#include <optional>

#include <stdexcept>
#include <string>

namespace msk::model {

Pose rotation_about(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& centre) {
  const Eigen::Quaterniond r(Eigen::AngleAxisd(angle, axis.normalized()));
  return {r, centre - r * centre};
}

Pose joint_motion(const Joint& joint, std::span<const double> q) {
  if (q.size() != joint.coordinates.size())
    throw std::invalid_argument("joint " + joint.name + " has " + std::to_string(joint.coordinates.size()) +
                                " coordinates, got " + std::to_string(q.size()) + " values");
  // Intrinsic rotations about the joint's axes, in order: R = R1(q1) R2(q2) ...
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond rest = Eigen::Quaterniond::Identity();
  for (size_t i = 0; i < q.size(); ++i) {
    const Eigen::Vector3d axis = joint.coordinates[i].axis.normalized();
    r = r * Eigen::Quaterniond(Eigen::AngleAxisd(q[i], axis));
    rest = rest * Eigen::Quaterniond(Eigen::AngleAxisd(joint.coordinates[i].rest_value, axis));
  }
  r = (r * rest.conjugate()).normalized();
  return {r, joint.centre - r * joint.centre};
}

Eigen::Vector3d coordinate_axis(const Joint& joint, std::span<const double> q, size_t k) {
  Eigen::Quaterniond before = Eigen::Quaterniond::Identity();
  for (size_t i = 0; i < k; ++i)
    before = before * Eigen::Quaterniond(Eigen::AngleAxisd(q[i], joint.coordinates[i].axis.normalized()));
  return (before * joint.coordinates[k].axis.normalized()).normalized();
}

std::vector<Pose> region_motions(const PatientModel& model, const std::map<std::string, double>& coordinates) {
  const size_t n = model.regions.size();
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < n; ++i) index.emplace(model.regions[i].name, i);
  std::vector<std::optional<Pose>> motion(n);
  // state: 0 not visited, 1 on the current parent chain, 2 done.
  std::vector<int> state(n, 0);

  auto joint_of = [&](const std::string& child) -> const Joint* {
    for (const Joint& j : model.joints)
      if (j.child_region == child) return &j;
    return nullptr;
  };
  auto own_motion = [&](const Region& region) -> Pose {
    const Joint* joint = joint_of(region.name);
    if (!joint || joint->kind == JointKind::weld) return {};
    if (joint->parent_region != region.parent)
      throw ModelError("region_motions: joint " + joint->name + " of region " + region.name + " names parent " +
                       joint->parent_region + " but the region's parent is " + region.parent);
    std::vector<double> q;
    q.reserve(joint->coordinates.size());
    for (const Coordinate& c : joint->coordinates) {
      const auto it = coordinates.find(c.name);
      const double v = it == coordinates.end() ? c.rest_value : it->second;
      if (!std::isfinite(v))
        throw ModelError("region_motions: coordinate " + c.name + " of joint " + joint->name + " is not finite");
      q.push_back(v);
    }
    return joint_motion(*joint, q);
  };

  // Resolves region i after its parent chain (explicit stack: chains can be long).
  auto resolve = [&](size_t start) {
    std::vector<size_t> chain{start};
    while (!chain.empty()) {
      const size_t i = chain.back();
      const Region& region = model.regions[i];
      if (state[i] == 2) {
        chain.pop_back();
        continue;
      }
      if (region.parent.empty()) {
        motion[i] = Pose{};
        state[i] = 2;
        chain.pop_back();
        continue;
      }
      const auto parent = index.find(region.parent);
      if (parent == index.end())
        throw ModelError("region_motions: region " + region.name + " has unknown parent " + region.parent);
      const size_t p = parent->second;
      if (state[p] == 2) {
        motion[i] = *motion[p] * own_motion(region);
        state[i] = 2;
        chain.pop_back();
      } else if (state[p] == 1 || p == i) {
        throw ModelError("region_motions: the parent chain of region " + region.name + " has a cycle");
      } else {
        state[i] = 1;
        chain.push_back(p);
      }
    }
  };
  for (size_t i = 0; i < n; ++i) resolve(i);

  std::vector<Pose> out;
  out.reserve(n);
  for (auto& m : motion) out.push_back(*m);
  return out;
}

}  // namespace msk::model
