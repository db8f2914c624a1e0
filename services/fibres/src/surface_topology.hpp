#pragma once
// Which triangle sides face each other across an edge (private to the library): the adjacency
// the isoline tracer walks and the signed distance's pseudo-normals need, found once per mesh.
#include <geometry/triangle_mesh.hpp>

#include <cstdint>
#include <vector>

namespace msk::fibres::detail {

/// Side s = 3·f + k of a mesh is the directed edge of triangle f from corner k to corner k + 1.
struct SurfaceTopology {
  /// Per side: the side of the other triangle on the same edge, running the opposite way, or -1
  /// when the edge has not exactly two such sides (a boundary, a non-manifold edge, or
  /// triangles oriented inconsistently) or the side's triangle repeats an index.
  std::vector<int32_t> partner;
  int64_t unpaired_sides = 0;     ///< sides of proper triangles with partner -1
  int64_t improper_triangles = 0; ///< triangles with a repeated index (all their sides -1)

  /// True when every triangle is proper and every side has its partner: a closed, consistently
  /// oriented surface without non-manifold edges.
  bool closed() const { return unpaired_sides == 0 && improper_triangles == 0; }
};

/// Whether triangle f of `mesh` has three different indices.
inline bool proper_triangle(const geometry::TriangleMesh& mesh, Eigen::Index f) {
  const auto t = mesh.triangles.row(f);
  return t(0) != t(1) && t(1) != t(2) && t(2) != t(0);
}

/// The side partners of `mesh`, O(T) (sides bucketed by their lower vertex, a counting sort).
/// Precondition: mesh.check() passes.
SurfaceTopology surface_topology(const geometry::TriangleMesh& mesh);

}  // namespace msk::fibres::detail
