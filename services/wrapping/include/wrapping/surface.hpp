#pragma once
/// \file Wrapping surfaces in their current pose: sphere, cylinder, sphere-capped cylinder
/// (the seed's three obstacle sets) and ellipsoid. Each is a frame (origin and axes in the
/// lab/model frame) and its dimensions; the cylinder axis is the frame's z axis.
#include <model/patient_model.hpp>

#include <Eigen/Core>

namespace msk::wrapping {

enum class SurfaceShape { sphere, cylinder, capped_cylinder, ellipsoid };

/// A wrapping surface. Radii: sphere r; cylinder and capped cylinder r, -, half length of the
/// cylindrical part (0: infinite for the cylinder); ellipsoid semi-axes a, b, c along x, y, z.
struct WrapSurface {
  SurfaceShape shape = SurfaceShape::sphere;
  model::Pose frame;  ///< surface frame → lab
  Eigen::Vector3d radii = Eigen::Vector3d::Zero();
  int quadrant = 0;  ///< 0 none, ±1 x, ±2 y, ±3 z (surface frame): the half the path must pass

  /// The surface of obstacle `o` moved by its region's motion `region_motion`.
  /// \throws std::invalid_argument naming the obstacle when a dimension is not positive and
  ///   finite or the pose is not finite.
  static WrapSurface from_obstacle(const model::Obstacle& o, const model::Pose& region_motion);

  /// Signed distance-like value in the surface frame: < 0 inside, 0 on, > 0 outside (exact
  /// distance for sphere, cylinder and capped cylinder; a first-order estimate for the ellipsoid).
  double signed_distance(const Eigen::Vector3d& lab_point) const;
  /// The closest point on the surface to `lab_point` (lab frame).
  Eigen::Vector3d project(const Eigen::Vector3d& lab_point) const;
};

}  // namespace msk::wrapping
