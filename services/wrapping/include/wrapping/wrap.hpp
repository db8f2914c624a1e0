#pragma once
/// \file The shortest path of a line-of-action segment around one wrapping surface (seed 000
/// §2, after Audenaert & Audenaert's global method). Sphere: closed form in the plane through
/// the centre and both endpoints. Cylinder: tangent points from both endpoints in the cross
/// section (the seed's equations x_I² + y_I² = r², x_I x_E + y_I y_E = r²) and a golden-section
/// search for the height of the exit point I (and of the entry point) minimising the length.
/// Sphere-capped cylinder and ellipsoid: a taut string of points kept outside the surface,
/// relaxed coarse to fine. A path that wrapped keeps winding the same way while it stays
/// wrapped (no jump to the other side between frames unless the straight line clears the
/// surface); a quadrant forces the side.
#include <wrapping/surface.hpp>

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <vector>

namespace msk::wrapping {

/// A wrapped (or straight) segment.
struct WrapPath {
  std::vector<Eigen::Vector3d> points;  ///< from P to Q (lab, m): P, contact arc samples, Q
  double length = 0;                    ///< m
  bool wrapped = false;                 ///< the path touches the surface
  /// Unit axis the path winds around (right-hand rule, from P to Q): kept from frame to frame
  /// so the path stays on its side. Zero when straight.
  Eigen::Vector3d winding = Eigen::Vector3d::Zero();
  int iterations = 0;  ///< search or relaxation steps taken
  /// An endpoint lies inside the surface: no wrap is defined, the segment is left straight.
  bool endpoint_inside = false;
};

/// Settings of a wrap.
struct WrapOptions {
  int arc_samples = 16;  ///< points on the contact arc in `points`
  /// The previous frame's winding axis (continuity); empty: the shortest side.
  std::optional<Eigen::Vector3d> previous_winding;
  double tolerance_m = 1e-10;  ///< of the golden-section search and the string relaxation
};

/// Wraps the segment p → q around `s`. An endpoint inside the surface gives the straight
/// segment with `endpoint_inside` set (the wrap is undefined there).
/// \throws std::invalid_argument when an endpoint is not finite.
WrapPath wrap_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const WrapSurface& s,
                      const WrapOptions& options = {});

/// The analytic shortest length around an infinite cylinder (unrolled: the cross-section path
/// length and the height difference as legs of a right triangle), winding around +z (side
/// +1) or -z (side -1) of the cylinder frame. For tests and as a cross-check.
double cylinder_path_length(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const WrapSurface& s, int side);

/// Golden-section minimisation of f on [a, b] to `tolerance`; returns the argument.
double golden_section_minimum(const std::function<double(double)>& f, double a, double b, double tolerance,
                              int* iterations = nullptr);

}  // namespace msk::wrapping
