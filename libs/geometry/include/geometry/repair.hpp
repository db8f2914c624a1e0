#pragma once
/// \file Repair of the defects real meshes ship with: coincident duplicate vertices, degenerate
/// triangles, duplicate and coincident opposite triangles (zero-volume flaps) and unused points.
#include <geometry/triangle_mesh.hpp>

#include <cstdint>
#include <vector>

namespace msk::geometry {

/// What repair() does. Every step can be switched off; the defaults run them all.
struct RepairOptions {
  /// Vertices closer than this fraction of the bounding-box diagonal are merged into the first
  /// of them (by index). 0 merges only exactly coincident vertices; values below 1e-15 behave as 0.
  double merge_tolerance_relative = 1e-12;
  bool merge_vertices = true;
  /// Drop triangles whose three indices are not distinct (after merging).
  bool drop_repeated_index = true;
  /// Drop triangles with distinct indices whose edge vectors' cross product is exactly zero.
  bool drop_zero_area = true;
  /// Drop extra copies of a triangle (same vertex set, same orientation), keeping the first.
  bool drop_duplicates = true;
  /// Drop pairs of triangles on the same vertex set with opposite orientation (both of them).
  bool drop_opposite_pairs = true;
  /// Drop vertices no triangle refers to; the survivors keep their relative order.
  bool drop_unreferenced = true;
};

/// What repair() changed.
struct RepairReport {
  int64_t merged_vertices = 0;        ///< vertices mapped onto an earlier coincident vertex
  int64_t repeated_index_triangles = 0;  ///< triangles dropped for a repeated index
  int64_t zero_area_triangles = 0;    ///< triangles dropped for zero area (distinct indices)
  int64_t duplicate_triangles = 0;    ///< extra same-orientation copies dropped
  int64_t opposite_pairs = 0;         ///< opposite pairs dropped (each pair is two triangles)
  int64_t unreferenced_vertices = 0;  ///< vertices dropped because no kept triangle uses them
  /// For every input vertex its index in the repaired mesh, or -1 if it was dropped (a merged
  /// vertex maps to its representative). Use it to carry per-point data along.
  std::vector<int32_t> vertex_map;
  /// For every triangle of the repaired mesh, its index in the input mesh.
  std::vector<int32_t> kept_triangles;

  /// Triangles removed in total.
  int64_t removed_triangles() const noexcept {
    return repeated_index_triangles + zero_area_triangles + duplicate_triangles + 2 * opposite_pairs;
  }
  /// Vertices removed in total (merged plus unreferenced).
  int64_t removed_vertices() const noexcept { return merged_vertices + unreferenced_vertices; }
};

/// Repairs `mesh` in place, in this order: merge coincident vertices, drop repeated-index and
/// zero-area triangles, cancel opposite pairs and drop duplicates (per vertex set: as many
/// opposite pairs as possible are removed, then all but one of the remaining same-orientation
/// copies), drop unreferenced vertices. Kept triangles and vertices keep their relative order.
/// Coordinates are never moved: a merged vertex takes its representative's position.
/// Precondition: mesh.check() passes (indices in range, finite coordinates); throws
/// std::invalid_argument naming the offending triangle or vertex otherwise, and
/// std::invalid_argument if merge_tolerance_relative is negative or not finite.
RepairReport repair(TriangleMesh& mesh, const RepairOptions& options = {});

}  // namespace msk::geometry
