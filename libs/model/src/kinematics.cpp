#include <model/kinematics.hpp>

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

}  // namespace msk::model
