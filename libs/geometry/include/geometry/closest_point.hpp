#pragma once
/// \file The nearest point of one triangle to a query (by Voronoi regions), and the nearest
/// point of a whole mesh by visiting every triangle: for a few queries on a large mesh (a
/// handful of landmarks on a bone), where building an AabbTree costs more than the queries.
#include <geometry/aabb_tree.hpp>
#include <geometry/triangle_mesh.hpp>

#include <Eigen/Core>

namespace msk::geometry {

/// Where on a triangle its nearest point to a query lies: corner k (0–2), the side from corner
/// k to corner k + 1 (3–5), or inside the face (6).
enum TriangleFeature : int { corner0 = 0, side0 = 3, face = 6 };

/// The nearest point of a triangle and the feature it lies on.
struct TriangleNearest {
  Eigen::Vector3d point;
  int feature;  ///< a TriangleFeature value
};

/// The nearest point of triangle (a, b, c) to p (any unit), by the Voronoi region p falls in:
/// the signs of the barycentric coordinates of p's projection and of its position along each
/// side. Precondition: the triangle has positive area (else the face case divides by zero).
inline TriangleNearest nearest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                           const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, corner0};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, corner0 + 1};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return {a + (d1 / (d1 - d3)) * ab, side0};
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, corner0 + 2};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return {a + (d2 / (d2 - d6)) * ac, side0 + 2};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), side0 + 1};
  const double scale = 1 / (va + vb + vc);
  return {a + (vb * scale) * ab + (vc * scale) * ac, face};
}

/// The nearest point of `mesh` to `p` (metres), visiting every triangle of positive area
/// (O(triangles) per query; an AabbTree answers many queries faster). Ties go to the lowest row.
/// \throws std::invalid_argument when `p` is not finite, mesh.check() fails, or no triangle
///   has positive area.
ClosestPoint closest_point(const TriangleMesh& mesh, const Eigen::Vector3d& p);

}  // namespace msk::geometry
