#pragma once
/// \file Combinatorial analysis of a triangle mesh (no geometry, no CGAL), shared by
/// validation.cpp and aabb_tree.cpp.
#include <geometry/triangle_mesh.hpp>
#include <geometry/validation.hpp>

namespace msk::geometry::detail {

/// Fills the combinatorial fields of `report`: counts, unreferenced, repeated-index and
/// duplicate triangles, edges (boundary, non-manifold, inconsistent), non-manifold vertices,
/// components, Euler characteristic, closed / two_manifold / consistently_oriented, genus.
/// Precondition: indices in range (mesh.check()). Leaves the metric and self-intersection fields.
void analyse_topology(const TriangleMesh& mesh, MeshReport& report);

/// True when every undirected edge of the proper (distinct-index) triangles is used by an even
/// number of them: the surface bounds a region, so ray-crossing parity decides inside/outside.
/// Precondition: indices in range.
bool every_edge_even(const TriangleMesh& mesh);

}  // namespace msk::geometry::detail
