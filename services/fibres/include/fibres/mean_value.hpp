#pragma once
/// \file Mean value coordinates of planar points with respect to closed polygons (Floater
/// 2003; Hormann & Floater 2006, "Mean value coordinates for arbitrary planar polygons"), and
/// the mapping of a template section onto an isoline contour with them (seed 001: "the position
/// of the fibres is expressed relative to the contour of the template using generalized
/// barycentric coordinates ... mapped on the muscle mesh using the same transformation").
///
/// A section's polygon is the boundary of the unit square [0,1]², sampled by arc length with K
/// points from the corner (0, 0) counter-clockwise: (0,0) → (1,0) → (1,1) → (0,1). The contour
/// (a closed 3D loop) is resampled by arc length to K points from a start index, in its own
/// order, so polygon point j corresponds to contour point j; a fibre's 3D point is
/// Σ_j w_j(p) · contour_j. Choosing the start (which contour point the corner (0, 0) lands on)
/// and the orientation (reverse the loop to flip it) is the caller's job.
#include <Eigen/Core>

#include <cstddef>
#include <utility>
#include <vector>

namespace msk::fibres {

/// The largest polygon / resampling size accepted (a guard against unchecked counts).
inline constexpr int max_polygon_samples = 100000;

/// The mean value coordinates of `p` with respect to the closed polygon `polygon` (vertices in
/// order, the closing edge implied; any orientation, convex or not). They sum to 1 and
/// reproduce linear functions: Σ w_i · polygon_i = p. A point on a vertex gets that vertex's
/// indicator, a point on an edge the linear interpolation along that edge (both detected with
/// a relative tolerance of 1e-12 of the local lengths). Points outside the polygon get the
/// (well-defined, possibly negative) extension of Hormann & Floater.
/// \throws std::invalid_argument when the polygon has fewer than 3 vertices or more than
///   max_polygon_samples, a coordinate is not finite, or the weights' sum vanishes (a
///   degenerate polygon, e.g. all vertices collinear with p).
Eigen::VectorXd mean_value_coordinates(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p);

/// mean_value_coordinates() against one polygon for many points: the polygon is checked once
/// and the per-point work needs no allocation. Holds scratch space, so one object serves one
/// thread at a time.
class MeanValueMap {
 public:
  /// \throws std::invalid_argument as mean_value_coordinates() does for the polygon.
  explicit MeanValueMap(std::vector<Eigen::Vector2d> polygon);
  /// Writes the coordinates of `p` into w[0, size()), the same values
  /// mean_value_coordinates(polygon, p) gives.
  /// \throws std::invalid_argument as mean_value_coordinates() does for the point.
  void coordinates(const Eigen::Vector2d& p, double* w);
  size_t size() const { return polygon_.size(); }

 private:
  std::vector<Eigen::Vector2d> polygon_;
  std::vector<Eigen::Vector2d> s_;  ///< for the boundary cases
  /// The polygon's coordinates, p's offsets to them, their lengths and tan(α/2) of each
  /// corner at p, flat with one slot more than the polygon (see coordinates()).
  std::vector<double> x_, y_, sx_, sy_, r_, tan_half_;
};

/// The boundary of [0,1]² as `samples` points spaced 4/samples apart by arc length, from the
/// corner (0, 0) counter-clockwise; `samples` must be a multiple of 4 so the corners are
/// vertices (each side gets samples/4 points).
/// \throws std::invalid_argument when samples < 4, is not a multiple of 4, or exceeds
///   max_polygon_samples.
std::vector<Eigen::Vector2d> unit_square_polygon(int samples);

/// `contour` (a closed loop; the closing edge from the last point to the first is implied, and
/// a repeated first point at the end is harmless) resampled to `samples` points equally spaced
/// by arc length, the first at contour[start], the rest following the contour's order.
/// \throws std::invalid_argument when the contour has fewer than 3 points, a coordinate is not
///   finite, its length is zero, `start` is out of range, or samples is outside
///   [3, max_polygon_samples].
std::vector<Eigen::Vector3d> resample_closed(const std::vector<Eigen::Vector3d>& contour, int samples,
                                             size_t start = 0);

/// Maps each template section point (x, y) ∈ [0,1]² onto the contour: the point's mean value
/// coordinates in unit_square_polygon(samples) applied to resample_closed(contour, samples,
/// start). A similarity image of the unit square's boundary maps to the same similarity of the
/// points; points inside the square land inside a convex contour.
/// \throws std::invalid_argument as unit_square_polygon and resample_closed do, or when a
///   section point is not finite.
std::vector<Eigen::Vector3d> map_section(const std::vector<Eigen::Vector2d>& section_points,
                                         const std::vector<Eigen::Vector3d>& contour, int samples = 64,
                                         size_t start = 0);

}  // namespace msk::fibres
