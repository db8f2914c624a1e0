#pragma once
/// \file Signed distance to a closed muscle surface for the decomposition's inside tests: the
/// nearest point from a geometry::TriangleBvh, and the sign from the angle-weighted
/// pseudo-normal of the nearest feature (face, edge or vertex; Bærentzen & Aanæs 2005), exact
/// for a closed, consistently oriented 2-manifold enclosing a positive volume. No ray-casting
/// structures are built for such a surface, which is the point: a decomposition builds one per call.
#include <geometry/aabb_tree.hpp>
#include <geometry/triangle_mesh.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <vector>

namespace msk::fibres {

/// The signed distance to one closed surface. Immutable after construction; queries may run
/// concurrently. A surface that is not a closed 2-manifold enclosing a positive volume (an
/// edge without exactly two oppositely running triangles, a vertex whose triangles form
/// several fans, a repeated-index triangle) is handed to a geometry::AabbTree, whose
/// signed_distance() (ray parity for such surfaces) then answers every query.
class SurfaceDistance {
 public:
  /// Builds the hierarchy over `mesh`'s triangles (m); the mesh is copied. Triangles with a
  /// repeated index or zero area are left out (a closed surface's neighbours cover them).
  /// \throws std::invalid_argument when `mesh` fails check() or has no triangle of positive area.
  explicit SurfaceDistance(const geometry::TriangleMesh& mesh);
  ~SurfaceDistance();
  SurfaceDistance(SurfaceDistance&&) noexcept;
  SurfaceDistance& operator=(SurfaceDistance&&) noexcept;
  SurfaceDistance(const SurfaceDistance&) = delete;
  SurfaceDistance& operator=(const SurfaceDistance&) = delete;

  /// The nearest surface point to `p` (m), its triangle (a row of the mesh) and the signed
  /// distance: negative inside, positive outside, 0 on the surface.
  /// \throws std::invalid_argument when `p` is not finite.
  geometry::SignedDistance signed_distance(const Eigen::Vector3d& p) const;

  /// True when the queries go to the geometry::AabbTree (not a closed 2-manifold).
  bool uses_fallback() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace msk::fibres
