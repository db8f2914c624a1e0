#pragma once
// The per-shape wrapping routines behind wrap_segment.
#include <wrapping/wrap.hpp>

namespace msk::wrapping::detail {

WrapPath wrap_sphere(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const WrapSurface& s, const WrapOptions& o);
WrapPath wrap_cylinder(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const WrapSurface& s, const WrapOptions& o);
/// Sphere-capped cylinder and ellipsoid: the taut string.
WrapPath wrap_string(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const WrapSurface& s, const WrapOptions& o);

/// An angle in [0, 2π).
double positive_angle(double a);
/// True when the arc middle (surface frame) lies in the quadrant's half (always for 0).
bool quadrant_ok(int quadrant, const Eigen::Vector3d& arc_middle_local);

}  // namespace msk::wrapping::detail
