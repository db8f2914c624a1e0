#pragma once
/// \file Forward kinematics of a Multibody at its coordinates q: every body's frame in the
/// ground, the markers' positions, and their analytic Jacobians d x / d q (each transform
/// axis contributes f'(q) times its world direction, crossed with the point's offset from
/// the axis's pivot for a rotation).
#include <kinematics/multibody.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace msk::kinematics {

/// One transform axis at q, in the ground frame.
struct AxisAtPose {
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit rotation axis, or translation direction
  Eigen::Vector3d pivot = Eigen::Vector3d::Zero();       ///< a point on a rotation's axis (m)
  double rate = 0;                                       ///< f'(q) of the axis's coordinate
  int coordinate = -1;
  bool rotation = true;
};

/// The model at one q: filled by pose_at, reused frame after frame (no allocation after the first).
struct MultibodyPose {
  std::vector<Eigen::Isometry3d> body;        ///< each body's frame in the ground
  std::vector<std::vector<AxisAtPose>> axes;  ///< per body, its joint's axes that a coordinate drives
};

/// Every body's frame and driven axis at `q` (one value per coordinate, rad or m).
/// \pre q.size() == multibody.coordinates().size().
void pose_at(const Multibody& multibody, const Eigen::VectorXd& q, MultibodyPose& out);

/// The ground position (m) of `location` fixed in body `body` (-1: the ground).
Eigen::Vector3d point_position(const MultibodyPose& pose, int body, const Eigen::Vector3d& location);

/// d x / d q of the point x fixed in body `body` at ground position `x`, into the 3 columns
/// of each coordinate (`jacobian` is 3 × coordinates, set to zero first).
void point_jacobian(const Multibody& multibody, const MultibodyPose& pose, int body, const Eigen::Vector3d& x,
                    Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> jacobian);

}  // namespace msk::kinematics
