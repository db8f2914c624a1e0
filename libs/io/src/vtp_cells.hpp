#pragma once
// The cell sections of a VTP Piece (Polys, Strips) and their triangulation.
#include "vtp_array.hpp"

#include <geometry/triangle_mesh.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace msk::io::meshio {

// One cell section (Polys or Strips): checked offsets and the still undecoded connectivity.
struct Cells {
  std::vector<int64_t> offsets;
  meshio::ArrayData connectivity;
  const tinyxml2::XMLElement* connectivity_el = nullptr;
  std::string label;

  /// Triangles the cells become (n-2 for a polygon or strip of n points, none below 3).
  uint64_t triangles() const;
  /// Whether every cell has exactly three points.
  bool all_triangles() const;
};

/// Reads the offsets (checked non-decreasing) and opens the connectivity of `section`
/// ("Polys", "Strips") of `piece`, which declares `count` such cells. Throws ParseError.
Cells read_cells(const VtpFile& file, const tinyxml2::XMLElement& piece, const char* section, uint64_t count);

/// Triangulates one piece's cells into rows [0, n) of `tris`, sized polys.triangles() +
/// strips.triangles(): polygons as fans, then strips. Indices are checked against `npoints`.
/// When `source` is given, each triangle's cell tuple (first_cell + polygon index, then
/// first_cell + polygon count + strip index) is appended to it. Throws ParseError.
void triangulate(const VtpFile& file, const Cells& polys, const Cells& strips, uint64_t npoints, uint64_t first_cell,
                 geometry::TriangleMatrix& tris, std::vector<uint64_t>* source);

}  // namespace msk::io::meshio
