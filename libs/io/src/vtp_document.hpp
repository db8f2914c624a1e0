#pragma once
// The shared part of the VTK XML PolyData readers: the file split into its XML structure and
// appended section, each Piece's counts, Points and point or cell data. parse_vtp (triangles)
// and parse_vtp_lines (polylines) read their cells on top of it.
#include <io/poly_data.hpp>

#include "vtp_array.hpp"

#include <tinyxml2.h>

#include <cstdint>
#include <string>
#include <vector>

namespace msk::io::meshio {

/// A parsed .vtp file: the array decoders' context, the XML document and its PolyData element.
struct VtpDocument {
  VtpFile file;
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLElement* poly = nullptr;
};

/// Parses `bytes` (the file `name`) into `out`: appended section split off, XML parsed, VTKFile
/// attributes read, appended offsets collected, PolyData found. `bytes` must outlive `out`.
/// Throws ParseError naming the file and line or byte.
void open_vtp(Bytes bytes, const std::string& name, VtpDocument& out);

/// A Piece's declared counts, each checked (points against max_vertices - points_before, the
/// cell total against overflow).
struct PieceCounts {
  uint64_t points = 0;
  uint64_t verts = 0;
  uint64_t lines = 0;
  uint64_t strips = 0;
  uint64_t polys = 0;
  uint64_t cells = 0;  ///< verts + lines + polys + strips: the CellData tuples
};

/// The counts of `piece`, which follows pieces holding `points_before` points. Throws ParseError.
PieceCounts piece_counts(const VtpFile& file, const tinyxml2::XMLElement& piece, uint64_t points_before);

/// The piece's `np` points (unit of the file), checked finite. Throws ParseError.
geometry::VertexMatrix read_points(const VtpFile& file, const tinyxml2::XMLElement& piece, uint64_t np);

/// The data arrays of one PointData or CellData `section` (may be null: none), `tuples` each;
/// String and Bit arrays are skipped, unnamed ones named "array<k>". `kind` names the section in
/// errors. Throws ParseError.
std::vector<DataArray> read_data(const VtpFile& file, const tinyxml2::XMLElement* section, const char* kind,
                                 uint64_t tuples);

/// Appends a later piece's arrays `add` to `into` (the first piece's, matched by name and
/// components); for the first piece (`first`), `into` becomes `add`. Throws ParseError.
void merge_arrays(const VtpFile& file, const tinyxml2::XMLElement& piece, std::vector<DataArray>& into,
                  std::vector<DataArray> add, bool first);

}  // namespace msk::io::meshio
