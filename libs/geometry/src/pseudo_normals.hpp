#pragma once
/// \file Angle-weighted pseudo-normals of a closed, consistently oriented 2-manifold
/// (Bærentzen & Aanæs, "Signed distance computation using the angle weighted pseudonormal",
/// 2005): the sign of (p − c)·n, with n the pseudo-normal of the face, edge or vertex on which
/// the closest point c lies, tells inside from outside. No CGAL.
#include <geometry/triangle_mesh.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <vector>

namespace msk::geometry::detail {

struct PseudoNormals {
  std::vector<Eigen::Vector3d> face;                 ///< unit, per triangle row
  std::vector<Eigen::Vector3d> vertex;               ///< angle-weighted, per vertex
  std::vector<std::array<Eigen::Vector3d, 3>> edge;  ///< per triangle row; edge k = corners k, k+1
};

/// The pseudo-normals, or nothing when the mesh is not a closed, consistently oriented
/// 2-manifold enclosing a positive volume (where the sign test would not hold).
/// Precondition: mesh.check() passes.
std::optional<PseudoNormals> pseudo_normals(const TriangleMesh& mesh);

/// The pseudo-normal at the point `c` of triangle `row` (the closest point of a query):
/// the face's when c is inside it, the edge's when on an edge, the vertex's at a corner.
Eigen::Vector3d pseudo_normal_at(const PseudoNormals& n, const TriangleMesh& mesh, Eigen::Index row,
                                 const Eigen::Vector3d& c);

}  // namespace msk::geometry::detail
