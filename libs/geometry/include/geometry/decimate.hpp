#pragma once
/// \file Mesh decimation by edge collapse (CGAL Surface_mesh_simplification, Lindstrom–Turk
/// cost and placement), for the multi-resolution scaling path.
#include <geometry/triangle_mesh.hpp>

namespace msk::geometry {

/// How far to decimate.
struct DecimateOptions {
  /// Stop when the triangle count is at most this fraction of the input's (0 < ratio ≤ 1).
  double triangle_ratio = 0.1;
  /// Never go below this many triangles.
  Eigen::Index min_triangles = 200;
};

/// A decimated copy of `mesh` (closed 2-manifold input stays closed and 2-manifold).
/// Non-manifold input is first made manifold (non-manifold vertices duplicated).
/// \throws std::invalid_argument for bad options or a mesh that fails check(), or that
///   CGAL cannot turn into a polygon mesh (naming why).
TriangleMesh decimate(const TriangleMesh& mesh, const DecimateOptions& options = {});

}  // namespace msk::geometry
