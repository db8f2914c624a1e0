#pragma once
/// \file Isolines of a piecewise-linear vertex field over a closed triangle mesh (seed 001,
/// Fig. 2c): the closed contours the fibre template's sections are mapped onto.
#include <geometry/triangle_mesh.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace msk::fibres {

/// A point on a mesh edge: below + t · (above − below), t ∈ (0, 1] (t = 1 when the level
/// passes through `above`).
struct EdgePoint {
  Eigen::Index below = 0, above = 0;
  double t = 0;
};

/// One closed isoline loop.
struct Contour {
  /// The loop's points in order (m), on mesh edges; closed, the first point not repeated. Seen
  /// from outside an outward-oriented mesh, the loop runs with the higher field values on its
  /// left, so all loops of one field turn the same way about the field's gradient.
  std::vector<Eigen::Vector3d> points;
  std::vector<EdgePoint> edges;  ///< where each point lies on the mesh, parallel to `points`
  double length_m = 0;           ///< perimeter (m), closing segment included
};

/// The loops where the linear interpolation of `field` over each triangle equals `value`,
/// longest first. Several loops come back when the level set has several components.
///
/// Levels through a vertex: a vertex with field == value counts as above the level (symbolic
/// perturbation: the topology is that of value − ε for an infinitesimal ε > 0), and its
/// crossing points sit exactly on it; repeated consecutive points are then dropped, and a loop
/// left with fewer than 3 points (a level touching the field only at a vertex) is dropped, so no
/// loop has a zero-length segment. Triangles with a repeated index are ignored.
/// \param mesh a closed, consistently oriented surface (m); each crossed edge must be shared by
///   exactly two triangles traversing it in opposite directions.
/// \param field one finite value per vertex, e.g. from harmonic_field().
/// \param value the level, finite; one outside the field's range gives no loops.
/// \throws std::invalid_argument naming the problem: `mesh` fails check(), `field` has the
///   wrong size or a non-finite value (named), `value` is not finite, or a loop does not close
///   (an open, non-manifold or inconsistently oriented mesh; the edge is named).
std::vector<Contour> isolines(const geometry::TriangleMesh& mesh, const Eigen::VectorXd& field, double value);

/// The isolines of fields over one mesh, with the mesh's edge adjacency found once (O(T)), so
/// each loop is followed from triangle to neighbouring triangle, and all levels come from one
/// pass over the triangles. Gives exactly what isolines() gives, level by level. Immutable
/// after construction; trace() may run concurrently.
class IsolineTracer {
 public:
  /// Copies `mesh` and finds which triangles share each edge.
  /// 	hrows std::invalid_argument when `mesh` fails check(). An open, non-manifold or
  ///   inconsistently oriented mesh is accepted; trace() throws when a loop crosses such an edge.
  explicit IsolineTracer(const geometry::TriangleMesh& mesh);

  /// isolines(mesh, field, value) for each of `values` (any order, repeats allowed): element i
  /// holds the loops at values[i], longest first. Same preconditions and exceptions as
  /// isolines(), for the first bad level.
  std::vector<std::vector<Contour>> trace(const Eigen::VectorXd& field, const std::vector<double>& values) const;
  /// One level: trace(field, {value}).front().
  std::vector<Contour> trace(const Eigen::VectorXd& field, double value) const;

 private:
  geometry::TriangleMesh mesh_;
  std::vector<int32_t> partner_;  ///< per side 3·f + k, the facing side or -1
};

/// The fraction of the field range left out at each end by isoline_levels().
inline constexpr double kIsolineLevelInset = 0.01;

/// The `sections` + 1 levels of a fibre of `sections` straight segments, evenly spaced from
/// kIsolineLevelInset to 1 − kIsolineLevelInset: strictly inside (0, 1), so each level has a
/// proper contour just off the attachment areas (fibre ends are joined to the attachment areas
/// separately). Increasing.
/// \throws std::invalid_argument unless 1 <= sections <= 100000.
std::vector<double> isoline_levels(int sections);

}  // namespace msk::fibres
