#include <fusion/rigid_fit.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <stdexcept>

namespace msk::fusion {
namespace {

// Horn's symmetric 4x4 matrix of the cross-covariance S (model → observed): its eigenvector
// of the largest eigenvalue is the optimal rotation quaternion (w, x, y, z).
Eigen::Matrix4d horn_matrix(const Eigen::Matrix3d& s) {
  Eigen::Matrix4d n;
  n << s(0, 0) + s(1, 1) + s(2, 2), s(1, 2) - s(2, 1), s(2, 0) - s(0, 2), s(0, 1) - s(1, 0),  //
      s(1, 2) - s(2, 1), s(0, 0) - s(1, 1) - s(2, 2), s(0, 1) + s(1, 0), s(2, 0) + s(0, 2),   //
      s(2, 0) - s(0, 2), s(0, 1) + s(1, 0), -s(0, 0) + s(1, 1) - s(2, 2), s(1, 2) + s(2, 1),  //
      s(0, 1) - s(1, 0), s(2, 0) + s(0, 2), s(1, 2) + s(2, 1), -s(0, 0) - s(1, 1) + s(2, 2);
  return n;
}

}  // namespace

void rigid_residuals(const model::Pose& pose, std::span<const Eigen::Vector3d> model,
                     std::span<const Eigen::Vector3d> observed, std::span<double> out) {
  const Eigen::Matrix3d r = pose.rotation.toRotationMatrix();
  for (size_t i = 0; i < model.size(); ++i) out[i] = (r * model[i] + pose.translation - observed[i]).norm();
}

RigidFit fit_rigid(std::span<const Eigen::Vector3d> model, std::span<const Eigen::Vector3d> observed,
                   std::span<const double> weights, double min_spread_m) {
  if (model.size() != observed.size() || model.size() != weights.size())
    throw std::invalid_argument("fit_rigid: model, observed and weights differ in length");
  double total = 0;
  int used = 0;
  Eigen::Vector3d cm = Eigen::Vector3d::Zero(), co = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < model.size(); ++i) {
    const double w = weights[i];
    if (!std::isfinite(w) || w < 0) throw std::invalid_argument("fit_rigid: weight " + std::to_string(i) + " invalid");
    if (w == 0) continue;
    total += w;
    ++used;
    cm += w * model[i];
    co += w * observed[i];
  }
  RigidFit fit;
  if (used == 0) return fit;
  cm /= total;
  co /= total;
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero(), spread = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < model.size(); ++i) {
    if (weights[i] == 0) continue;
    const Eigen::Vector3d a = model[i] - cm;
    s += weights[i] * a * (observed[i] - co).transpose();
    spread += weights[i] * a * a.transpose();
  }
  // The second-largest principal variance of the model points: zero for collinear points.
  const Eigen::Vector3d var = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(spread / total).eigenvalues();
  fit.determined = used >= 3 && var(1) > min_spread_m * min_spread_m;
  if (fit.determined) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(horn_matrix(s));
    const Eigen::Vector4d q = eig.eigenvectors().col(3);
    fit.pose.rotation = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized();
  }
  fit.pose.translation = co - fit.pose.rotation * cm;
  double sum = 0;
  const Eigen::Matrix3d r = fit.pose.rotation.toRotationMatrix();
  for (size_t i = 0; i < model.size(); ++i) {
    if (weights[i] == 0) continue;
    const double d = (r * model[i] + fit.pose.translation - observed[i]).norm();
    sum += weights[i] * d * d;
    fit.max_residual = std::max(fit.max_residual, d);
  }
  fit.rms = std::sqrt(sum / total);
  return fit;
}

}  // namespace msk::fusion
