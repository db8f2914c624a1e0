#include <model/joint_angles.hpp>

#include <model/errors.hpp>

#include <model/kinematics.hpp>

#include <Eigen/Dense>

#include <stdexcept>

namespace msk::model {

double joint_rotation_error(const Joint& joint, const Pose& relative_motion,
                            std::span<const double> q) {
  const Pose m = joint_motion(joint, q);
  return Eigen::AngleAxisd(m.rotation.conjugate() * relative_motion.rotation).angle();
}

std::vector<double> joint_coordinates(const Joint& joint, const Pose& relative_motion,
                                      std::span<const double> initial) {
  const size_t n = joint.coordinates.size();
  if (!initial.empty() && initial.size() != n)
    throw std::invalid_argument("joint " + joint.name + ": " + std::to_string(initial.size()) +
                                " initial values for " + std::to_string(n) + " coordinates");
  std::vector<double> q(n);
  for (size_t i = 0; i < n; ++i) q[i] = initial.empty() ? joint.coordinates[i].rest_value : initial[i];
  if (n == 0) return q;
  // Target of R(q): the relative rotation times the rest rotation R(q_rest).
  Eigen::Quaterniond rest = Eigen::Quaterniond::Identity();
  for (const auto& c : joint.coordinates) rest = rest * Eigen::Quaterniond(Eigen::AngleAxisd(c.rest_value, c.axis.normalized()));
  const Eigen::Quaterniond target = (relative_motion.rotation * rest).normalized();
  Eigen::MatrixXd jac(3, static_cast<Eigen::Index>(n));
  for (int it = 0; it < 30; ++it) {
    // Space-frame angular velocity of each coordinate: the preceding rotations applied to its axis.
    Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d axis = joint.coordinates[i].axis.normalized();
      jac.col(static_cast<Eigen::Index>(i)) = r * axis;
      r = r * Eigen::Quaterniond(Eigen::AngleAxisd(q[i], axis));
    }
    const Eigen::AngleAxisd err(target * r.conjugate());
    const Eigen::Vector3d e = err.angle() * err.axis();
    if (e.norm() < 1e-13) break;
    const Eigen::VectorXd dq = jac.completeOrthogonalDecomposition().solve(e);
    for (size_t i = 0; i < n; ++i) q[i] += dq(static_cast<Eigen::Index>(i));
    if (dq.norm() < 1e-14) break;
  }
  return q;
}

std::map<std::string, double> coordinate_values(const PatientModel& model, const std::vector<Pose>& region_motions,
                                                const std::map<std::string, double>& previous) {
  if (region_motions.size() != model.regions.size())
    throw std::invalid_argument("coordinate_values: " + std::to_string(region_motions.size()) + " motions for " +
                                std::to_string(model.regions.size()) + " regions");
  auto index = [&](const std::string& name, const Joint& j) {
    for (size_t i = 0; i < model.regions.size(); ++i)
      if (model.regions[i].name == name) return i;
    throw ModelError("joint " + j.name + ": region " + name + " is not in model '" + model.subject + "'");
  };
  std::map<std::string, double> out;
  std::vector<double> start;
  for (const auto& j : model.joints) {
    if (j.parent_region.empty() || j.coordinates.empty()) continue;
    const Pose relative = region_motions[index(j.parent_region, j)].inverse() * region_motions[index(j.child_region, j)];
    start.clear();
    for (const auto& c : j.coordinates) {
      const auto it = previous.find(c.name);
      start.push_back(it != previous.end() ? it->second : c.rest_value);
    }
    const auto q = joint_coordinates(j, relative, start);
    for (size_t k = 0; k < q.size(); ++k) out[j.coordinates[k].name] = q[k];
  }
  return out;
}

}  // namespace msk::model
