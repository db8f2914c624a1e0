#pragma once
/// \file Closed-form weighted least-squares rigid registration of corresponding point sets
/// (Horn 1987, unit quaternions): the rotation and translation that carry model points onto
/// observed points with the smallest weighted sum of squared distances.
#include <model/patient_model.hpp>

#include <Eigen/Core>

#include <span>

namespace msk::fusion {

/// The result of a rigid fit.
struct RigidFit {
  model::Pose pose;         ///< observed ≈ pose * model
  double rms = 0;           ///< weighted RMS of |pose * model_i - observed_i| (m)
  double max_residual = 0;  ///< largest residual (m)
  /// True when the points determine a rotation: at least three with non-zero weight, not
  /// collinear (the second principal spread of the model points exceeds min_spread).
  bool determined = false;
};

/// Weighted rigid fit of `model` onto `observed` (same length, metres). Weights must be
/// finite and non-negative; points with weight 0 are ignored. `min_spread_m` is the smallest
/// RMS distance from the best-fit line of the model points that still counts as non-collinear.
/// When the fit is not determined the pose is the best translation only (identity rotation).
/// \throws std::invalid_argument when the spans differ in length or a weight is negative or
///   not finite.
RigidFit fit_rigid(std::span<const Eigen::Vector3d> model, std::span<const Eigen::Vector3d> observed,
                   std::span<const double> weights, double min_spread_m = 1e-3);

/// The residual |pose * model - observed| of each pair (m), written to `out` (same length).
void rigid_residuals(const model::Pose& pose, std::span<const Eigen::Vector3d> model,
                     std::span<const Eigen::Vector3d> observed, std::span<double> out);

}  // namespace msk::fusion
