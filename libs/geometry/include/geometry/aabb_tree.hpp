#pragma once
/// \file Closest-point and inside/outside queries against a triangle mesh: closest points from a
/// geometry::TriangleBvh, ray casts for the side through a CGAL AABB tree (hidden behind a pimpl
/// so this header needs no CGAL).
#include <geometry/triangle_mesh.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>

namespace msk::geometry {

/// The point of a mesh nearest to a query.
struct ClosestPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< metres
  Eigen::Index triangle = -1;                       ///< row of the mesh's triangle matrix
  double distance = 0;                              ///< metres, Euclidean
};

/// The nearest point of a closed mesh and the signed distance to it.
struct SignedDistance {
  ClosestPoint closest;
  double value = 0;  ///< metres: −distance inside, +distance outside (0 on the surface)
};

/// Where a point lies relative to a closed mesh.
enum class Side { inside, outside, on_boundary };

/// An AABB tree over the triangles of one mesh, built once; the mesh is copied, so the tree
/// stays valid when the mesh changes or goes away. Triangles with a repeated index or collinear
/// corners (exact test) are left out. Queries are const and may run concurrently. A moved-from
/// tree may only be destroyed or assigned to.
class AabbTree {
 public:
  /// Builds the tree (O(n log n)). Precondition: mesh.check() passes; throws
  /// std::invalid_argument naming the bad triangle or vertex otherwise.
  explicit AabbTree(const TriangleMesh& mesh);
  ~AabbTree();
  AabbTree(AabbTree&&) noexcept;
  AabbTree& operator=(AabbTree&&) noexcept;
  AabbTree(const AabbTree&) = delete;
  AabbTree& operator=(const AabbTree&) = delete;

  /// The axis-aligned bounding box of the tree's triangles (metres; empty for no triangles):
  /// a point outside it is outside the mesh, without a query.
  const Eigen::AlignedBox3d& bounds() const noexcept;
  /// Triangles in the tree (proper, non-degenerate ones).
  Eigen::Index size() const noexcept;
  /// True when inside()/side() may be asked: every edge is shared by an even number of
  /// triangles (a closed surface, non-manifold edges allowed) and there is at least one triangle.
  bool closed() const noexcept;

  /// The nearest point of the mesh to `p` (metres). `near_triangle`, when a row of the mesh
  /// (e.g. the last answer for a point that has moved little), is where the search starts: it
  /// bounds the distance from the outset, so far fewer of the tree's boxes are opened; the
  /// answer is the same (on a tie in distance, that triangle). Throws std::logic_error if the
  /// tree is empty and std::invalid_argument if `p` is not finite.
  ClosestPoint closest_point(const Eigen::Vector3d& p, Eigen::Index near_triangle = -1) const;

  /// Whether `p` (metres) is inside, outside or exactly on the surface, by the parity of exact
  /// ray crossings (rays that graze an edge, a vertex or a triangle's plane are re-cast in
  /// another direction). Throws std::logic_error if !closed(), std::invalid_argument if `p` is
  /// not finite, std::runtime_error if 64 directions in a row were degenerate.
  Side side(const Eigen::Vector3d& p) const;

  /// The nearest point and the signed distance, in one closest-point query: the sign is that
  /// of (p − c)·n with n the angle-weighted pseudo-normal where the closest point c lies
  /// (Bærentzen & Aanæs 2005), exact for a closed, consistently oriented 2-manifold enclosing
  /// a positive volume; for any other closed mesh the sign comes from side() (slower).
  /// Throws as closest_point() and, for the fallback, as side().
  SignedDistance signed_distance(const Eigen::Vector3d& p, Eigen::Index near_triangle = -1) const;
  /// signed_distance(p) for a p whose signed distance is known to lie in [lower, upper] (m),
  /// e.g. from a DistanceGrid: where that interval holds only one of ±distance, it gives the
  /// sign and no side test is made. Precondition: lower ≤ signed_distance(p).value ≤ upper (an
  /// interval that does not hold it gives a wrong sign). `near_triangle` as for
  /// closest_point(). Throws as signed_distance(p).
  SignedDistance signed_distance(const Eigen::Vector3d& p, double lower, double upper,
                                 Eigen::Index near_triangle = -1) const;
  /// side(p) == Side::inside; same preconditions and exceptions.
  bool inside(const Eigen::Vector3d& p) const { return side(p) == Side::inside; }

 private:
  /// The signed distance of p whose nearest point is `closest`: its sign from the
  /// pseudo-normal there, or from side() for a mesh without pseudo-normals.
  SignedDistance with_sign(const Eigen::Vector3d& p, const ClosestPoint& closest) const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace msk::geometry
