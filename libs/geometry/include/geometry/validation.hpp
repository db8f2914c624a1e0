#pragma once
/// \file The validation report of a triangle mesh: topology (closed, 2-manifold, orientation,
/// components, Euler characteristic, genus), self-intersections and the enclosed volume and area.
#include <geometry/triangle_mesh.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace msk::geometry {

/// What validate() computes beyond the cheap combinatorial and metric figures.
struct ValidationOptions {
  /// Count self-intersecting triangle pairs (exact predicates; about a second on 90K triangles).
  bool self_intersections = true;
};

/// The findings of validate(). Counts are over the mesh as given: no vertex merging happens, so
/// unmerged duplicate vertices show up as boundary edges (run repair() first for a fair report).
struct MeshReport {
  int64_t vertex_count = 0;
  int64_t triangle_count = 0;
  int64_t unreferenced_vertex_count = 0;  ///< vertices no triangle uses
  int64_t repeated_index_triangle_count = 0;  ///< triangles with a repeated vertex index
  int64_t zero_area_triangle_count = 0;  ///< distinct indices but collinear corners (exact test)
  int64_t duplicate_triangle_count = 0;  ///< triangles on the vertex set of an earlier one (any orientation)
  int64_t edge_count = 0;                ///< distinct undirected edges
  int64_t boundary_edge_count = 0;       ///< edges with exactly one triangle
  int64_t non_manifold_edge_count = 0;   ///< edges with more than two triangles
  int64_t non_manifold_vertex_count = 0;  ///< vertices whose triangles form more than one fan
  int64_t inconsistent_edge_count = 0;   ///< two-triangle edges traversed in the same direction by both
  int64_t connected_components = 0;      ///< vertex-connected pieces of the triangles
  int64_t euler_characteristic = 0;      ///< V - E + F over referenced vertices and proper triangles
  bool closed = false;                   ///< no boundary edge (and at least one triangle)
  bool two_manifold = false;             ///< no repeated-index triangle, non-manifold edge or vertex
  bool consistently_oriented = false;    ///< no inconsistent edge
  bool outward_oriented = false;         ///< closed, 2-manifold, consistently oriented, volume > 0
  /// Total genus, sum over components of (2 - chi_i) / 2; only for closed, consistently
  /// oriented 2-manifolds.
  std::optional<int64_t> genus;
  /// Pairs of triangles that intersect other than in their shared vertex or edge (coincident
  /// faces included); nullopt when ValidationOptions::self_intersections is off.
  std::optional<int64_t> self_intersecting_pair_count;
  /// Signed enclosed volume in m^3 by the divergence theorem (positive when outward oriented).
  /// Only meaningful for a closed mesh; otherwise it is the cone volume from the bbox centre.
  double volume_m3 = 0;
  double area_m2 = 0;  ///< surface area in m^2 (repeated-index triangles contribute 0)
  bool closed_two_manifold() const noexcept { return closed && two_manifold; }
};

/// Validates `mesh` (vertices in metres). Self-intersections use CGAL's box intersection and
/// exact predicates (Epick); everything else is combinatorial or plain double arithmetic with
/// compensated summation. Precondition: mesh.check() passes; throws std::invalid_argument
/// naming the bad triangle or vertex otherwise.
MeshReport validate(const TriangleMesh& mesh, const ValidationOptions& options = {});

/// The signed volume (m^3) enclosed by `mesh` by the divergence theorem: the sum over triangles
/// of det(a - c, b - c, d - c) / 6 with c the bounding-box centre, compensated (Neumaier)
/// summation. Positive for an outward-oriented closed mesh; for an open mesh it depends on c.
/// Precondition: indices in range (mesh.check()); no checks are made here.
double enclosed_volume(const TriangleMesh& mesh) noexcept;

/// The surface area (m^2) of `mesh`, compensated summation. Precondition: indices in range.
double surface_area(const TriangleMesh& mesh) noexcept;

/// A multi-line human-readable rendering of `report` (one "name: value" per line, volume in
/// cm^3 and m^3, area in cm^2 and m^2). Never throws except std::bad_alloc.
std::string to_text(const MeshReport& report);

}  // namespace msk::geometry
