#include <kinematics/inverse.hpp>

#include <Eigen/Cholesky>

#include <algorithm>

#include <cmath>
#include <string>

namespace msk::kinematics {
namespace {

bool observed_at(std::span<const Eigen::Vector3d> observed, std::span<const uint8_t> valid, size_t i) {
  return valid[i] != 0 && observed[i].allFinite();
}

}  // namespace

InverseKinematics::InverseKinematics(const Multibody& multibody, std::vector<MarkerTask> markers,
                                     std::vector<CoordinateTask> coordinates, InverseKinematicsOptions options)
    : multibody_(multibody),
      markers_(std::move(markers)),
      coordinates_(std::move(coordinates)),
      options_(options),
      start_(multibody.default_coordinates()) {
  const auto n_markers = static_cast<int>(multibody.markers().size());
  const auto n_coordinates = static_cast<int>(multibody.coordinates().size());
  for (const auto& t : markers_)
    if (t.marker < 0 || t.marker >= n_markers || !(t.weight >= 0))
      throw KinematicsError("inverse kinematics: marker task " + std::to_string(t.marker) +
                            (t.weight >= 0 ? " names no marker of the model" : " has a negative weight"));
  for (const auto& t : coordinates_)
    if (t.coordinate < 0 || t.coordinate >= n_coordinates || !(t.weight >= 0) || !std::isfinite(t.value))
      throw KinematicsError("inverse kinematics: coordinate task " + std::to_string(t.coordinate) +
                            " names no coordinate of the model, or has a negative weight or no value");
  free_index_.assign(static_cast<size_t>(n_coordinates), -1);
  for (int c = 0; c < n_coordinates; ++c) {
    if (multibody.coordinates()[static_cast<size_t>(c)].locked) continue;
    if (strict_couplings() && multibody.is_coupled(c)) continue;
    free_index_[static_cast<size_t>(c)] = static_cast<int>(free_.size());
    free_.push_back(c);
  }
  point_jacobian_.resize(3, n_coordinates);
}

bool InverseKinematics::strict_couplings() const noexcept {
  return !(options_.constraint_weight > 0) || std::isinf(options_.constraint_weight);
}

void InverseKinematics::set_start(const Eigen::VectorXd& q) { start_ = q; }

void InverseKinematics::keep_within_ranges(Eigen::VectorXd& q) const {
  const auto& cs = multibody_.coordinates();
  for (size_t c = 0; c < cs.size(); ++c) {
    const auto i = static_cast<Eigen::Index>(c);
    if (cs[c].locked) q[i] = cs[c].default_value;
    if (cs[c].clamped) q[i] = std::clamp(q[i], cs[c].range_min, cs[c].range_max);
  }
  if (strict_couplings()) multibody_.apply_couplings(q);
}

void InverseKinematics::residuals(const Eigen::VectorXd& q, std::span<const Eigen::Vector3d> observed,
                                  std::span<const uint8_t> valid, Eigen::VectorXd& r, Eigen::MatrixXd* jacobian) const {
  pose_at(multibody_, q, pose_);
  const auto& couplings = multibody_.couplings();
  const bool strict = strict_couplings();
  const auto rows =
      static_cast<Eigen::Index>(3 * markers_.size() + coordinates_.size() + (strict ? 0 : couplings.size()));
  r.setZero(rows);
  if (jacobian) jacobian->setZero(rows, static_cast<Eigen::Index>(free_.size()));
  // d q_dependent / d q_independent of each coupler, at q.
  const auto slope = [&](const CoordinateCoupling& k) { return k.scale * k.function.derivative(q[k.independent]); };
  for (size_t i = 0; i < markers_.size(); ++i) {
    if (!observed_at(observed, valid, i)) continue;  // a dropped marker keeps zero rows
    const MultibodyMarker& m = multibody_.markers()[static_cast<size_t>(markers_[i].marker)];
    const double w = std::sqrt(markers_[i].weight);
    const Eigen::Vector3d x = point_position(pose_, m.body, m.location);
    const auto row = static_cast<Eigen::Index>(3 * i);
    r.segment<3>(row) = w * (x - observed[i]);
    if (!jacobian) continue;
    point_jacobian(multibody_, pose_, m.body, x, point_jacobian_);
    for (size_t f = 0; f < free_.size(); ++f)
      jacobian->block<3, 1>(row, static_cast<Eigen::Index>(f)) = w * point_jacobian_.col(free_[f]);
    if (!strict) continue;
    for (const auto& k : couplings)  // a coupled coordinate moves with its independent one
      if (const int f = free_index_[static_cast<size_t>(k.independent)]; f >= 0)
        jacobian->block<3, 1>(row, f) += w * slope(k) * point_jacobian_.col(k.dependent);
  }
  for (size_t k = 0; k < coordinates_.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(3 * markers_.size() + k);
    const double w = std::sqrt(coordinates_[k].weight);
    const int c = coordinates_[k].coordinate;
    r[row] = w * (q[c] - coordinates_[k].value);
    if (!jacobian) continue;
    if (const int f = free_index_[static_cast<size_t>(c)]; f >= 0) (*jacobian)(row, f) = w;
    if (!strict) continue;
    for (const auto& coupling : couplings)
      if (const int f = free_index_[static_cast<size_t>(coupling.independent)]; coupling.dependent == c && f >= 0)
        (*jacobian)(row, f) += w * slope(coupling);
  }
  if (strict) return;
  const double w = std::sqrt(options_.constraint_weight);
  for (size_t k = 0; k < couplings.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(3 * markers_.size() + coordinates_.size() + k);
    const CoordinateCoupling& coupling = couplings[k];
    r[row] = w * (q[coupling.dependent] - coupling.scale * coupling.function.value(q[coupling.independent]));
    if (!jacobian) continue;
    if (const int f = free_index_[static_cast<size_t>(coupling.dependent)]; f >= 0) (*jacobian)(row, f) += w;
    if (const int f = free_index_[static_cast<size_t>(coupling.independent)]; f >= 0)
      (*jacobian)(row, f) -= w * slope(coupling);
  }
}

double InverseKinematics::cost(const Eigen::VectorXd& q, std::span<const Eigen::Vector3d> observed,
                               std::span<const uint8_t> valid) const {
  Eigen::VectorXd r;
  residuals(q, observed, valid, r, nullptr);
  return r.squaredNorm();
}

const InverseKinematicsFrame& InverseKinematics::solve(std::span<const Eigen::Vector3d> observed,
                                                       std::span<const uint8_t> valid) {
  Eigen::VectorXd q = start_;
  keep_within_ranges(q);
  Eigen::VectorXd r, r_try;
  Eigen::MatrixXd j;
  residuals(q, observed, valid, r, &j);
  double cost = r.squaredNorm(), lambda = 1e-3;
  const auto n = static_cast<Eigen::Index>(free_.size());
  Eigen::VectorXd gradient = 2 * j.transpose() * r;
  int iterations = 0;
  // Converged: the gradient below the accuracy and the last Gauss-Newton step shorter than it
  // (rad or m), so a poorly determined coordinate is also settled to that accuracy.
  bool converged = n == 0 || gradient.lpNorm<Eigen::Infinity>() == 0;
  while (!converged && iterations < options_.max_iterations) {
    ++iterations;
    const Eigen::MatrixXd jtj = j.transpose() * j;
    bool stepped = false;
    double step = 0;
    // Levenberg–Marquardt: damp until a step lowers the cost (or the damping says it cannot).
    while (!stepped && lambda < 1e12) {
      Eigen::MatrixXd a = jtj;
      a.diagonal() += lambda * (jtj.diagonal().array() + 1e-9).matrix();
      const Eigen::VectorXd delta = a.ldlt().solve(-j.transpose() * r);
      Eigen::VectorXd q_try = q;
      for (Eigen::Index f = 0; f < n; ++f) q_try[free_[static_cast<size_t>(f)]] += delta[f];
      keep_within_ranges(q_try);
      residuals(q_try, observed, valid, r_try, nullptr);
      const double c = r_try.squaredNorm();
      if (c < cost) {
        step = (q_try - q).lpNorm<Eigen::Infinity>();
        q = std::move(q_try);
        cost = c;
        lambda = std::max(lambda / 3, 1e-9);
        stepped = true;
      } else {
        lambda *= 4;
      }
    }
    residuals(q, observed, valid, r, &j);
    gradient = 2 * j.transpose() * r;
    const bool flat = gradient.lpNorm<Eigen::Infinity>() < options_.accuracy;
    // No step lowers the cost: a minimum within the ranges when the gradient is flat there.
    converged = flat && (!stepped || step < options_.accuracy);
    if (!stepped) break;
  }
  frame_.q = q;
  frame_.cost = r.squaredNorm();
  frame_.gradient = n == 0 ? 0 : gradient.lpNorm<Eigen::Infinity>();
  frame_.iterations = iterations;
  frame_.converged = converged;
  frame_.marker_errors.assign(markers_.size(), std::nan(""));
  frame_.total_squared_error = frame_.max = 0;
  frame_.max_marker = -1;
  frame_.markers_used = 0;
  for (size_t i = 0; i < markers_.size(); ++i) {
    if (!observed_at(observed, valid, i)) continue;
    const MultibodyMarker& m = multibody_.markers()[static_cast<size_t>(markers_[i].marker)];
    const double e = (point_position(pose_, m.body, m.location) - observed[i]).norm();
    frame_.marker_errors[i] = e;
    frame_.total_squared_error += e * e;
    if (frame_.max_marker < 0 || e > frame_.max) frame_.max = e, frame_.max_marker = static_cast<int>(i);
    ++frame_.markers_used;
  }
  frame_.rms = frame_.markers_used ? std::sqrt(frame_.total_squared_error / frame_.markers_used) : 0;
  start_ = q;
  return frame_;
}

}  // namespace msk::kinematics
