#pragma once
/// \file Functional joint centres from marker motion. Kirk et al. (seed 000 §4): the centre is
/// the point, fixed in the parent segment, whose distances to the child segment's markers
/// vary least over the frames (mean of the per-marker variances), found by nonlinear
/// conjugate gradients. A sphere fit (one centre, one radius per marker, linear least
/// squares) is given for comparison and as the starting point.
#include <Eigen/Core>

#include <vector>

namespace msk::fusion {

/// Child-segment marker positions expressed in the parent segment's frame: one trajectory
/// per marker (only the frames where it was seen), metres.
using MarkerTrajectories = std::vector<std::vector<Eigen::Vector3d>>;

/// A joint-centre estimate.
struct JointCentreEstimate {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< in the frame of the trajectories (m)
  double rms_deviation_m = 0;                        ///< RMS over markers and frames of the distance minus its mean
  /// Standard error of the centre (m): the largest axis of its covariance, from the residual
  /// variance and the curvature of the objective. Large when the motion is planar or small.
  double standard_error_m = 0;
  /// sqrt(smallest / largest curvature of the objective): near 0 when the motion stays in
  /// one plane (the centre along the axis is then not determined), ~0.3–0.6 for a star arc.
  double conditioning = 0;
  /// 0..1: exp(-standard_error / 2 mm) × min(1, conditioning / 0.2); 1 for noiseless
  /// multi-axis motion.
  double confidence = 0;
  int iterations = 0;
  bool converged = false;
  size_t samples = 0;  ///< marker positions used
};

/// Kirk's minimum-variance solver settings.
struct KirkOptions {
  int max_iterations = 500;
  double gradient_tolerance = 1e-14;  ///< stop when |gradient| falls below (m)
  double step_tolerance_m = 1e-12;    ///< ...or the centre moves less than this in a step
};

/// Sphere fit: the common centre of spheres, one per marker, through its trajectory.
/// \throws std::invalid_argument with fewer than 4 samples in total or a marker with none.
JointCentreEstimate fit_joint_centre_sphere(const MarkerTrajectories& markers);

/// Kirk et al.'s minimum distance-variance centre, started from `initial` (e.g. the sphere
/// fit or the model's joint centre).
/// \throws std::invalid_argument when a marker has fewer than 2 samples or there are none.
JointCentreEstimate fit_joint_centre_kirk(const MarkerTrajectories& markers, const Eigen::Vector3d& initial,
                                          const KirkOptions& options = {});

}  // namespace msk::fusion
