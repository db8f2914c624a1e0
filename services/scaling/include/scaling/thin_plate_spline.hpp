#pragma once
/// \file Thin-plate-spline warping of 3-D space from source to target landmarks (seed 002):
/// f(x) = A x + b + Σ w_i φ(|x - p_i|) with the 3-D biharmonic kernel φ(r) = r, and a bending
/// penalty λ (λ = 0 interpolates; larger λ approaches the best affine map).
#include <Eigen/Core>

#include <vector>

namespace msk::scaling {

/// A thin-plate spline fitted once; evaluate it on any number of points.
class ThinPlateSpline {
 public:
  /// Fits the spline mapping `source` rows onto `target` rows (metres, ≥ 4 non-coplanar
  /// points) with bending penalty `lambda` (≥ 0, in metres: the kernel diagonal is
  /// increased by lambda times each point's weight inverse).
  /// \throws std::invalid_argument for mismatched sizes, fewer than 4 points, non-finite
  ///   values, duplicate source points (with lambda = 0), or coplanar source points.
  ThinPlateSpline(const Eigen::Matrix<double, Eigen::Dynamic, 3>& source,
                  const Eigen::Matrix<double, Eigen::Dynamic, 3>& target, double lambda = 0.0,
                  const std::vector<double>& weights = {});

  /// The warped position of `x`.
  Eigen::Vector3d operator()(const Eigen::Vector3d& x) const;
  /// The Jacobian (3×3) of the warp at `x` (for warping directions and sizes).
  Eigen::Matrix3d jacobian(const Eigen::Vector3d& x) const;
  /// Warps every row of `points` in place (parallel over rows).
  void warp(Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& points) const;
  /// The affine part (A, b).
  const Eigen::Matrix3d& affine() const noexcept { return a_; }
  const Eigen::Vector3d& translation() const noexcept { return b_; }
  /// RMS distance of the warped source points from their targets (m): 0 when lambda = 0.
  double landmark_rms() const noexcept { return rms_; }

 private:
  Eigen::Matrix<double, Eigen::Dynamic, 3> source_;
  Eigen::Matrix<double, Eigen::Dynamic, 3> w_;
  Eigen::Matrix3d a_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b_ = Eigen::Vector3d::Zero();
  double rms_ = 0;
};

}  // namespace msk::scaling
