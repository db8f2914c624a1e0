#pragma once
/// \file Legacy VTK (.vtk) PolyData: reader (ASCII and BINARY, file versions 1.0 to 5.1) and a
/// small writer.
///
/// Read: POINTS (any numeric type), POLYGONS (n-gons triangulated as fans around their first
/// point), TRIANGLE_STRIPS (to triangles, every other one flipped so the strip's orientation
/// holds), VERTICES and LINES (skipped), both the classic cell layout and 5.x's OFFSETS /
/// CONNECTIVITY, POINT_DATA / CELL_DATA with SCALARS, VECTORS, NORMALS, TEXTURE_COORDINATES,
/// TENSORS, COLOR_SCALARS, GLOBAL_IDS, EDGE_FLAGS and FIELD arrays (LOOKUP_TABLE and METADATA
/// blocks skipped). Cell data are given per triangle: each triangle carries the values of the
/// polygon or strip it came from. Unused points are kept (geometry::repair drops them).
/// BINARY data are big-endian, as VTK writes them.
///
/// Hostile input: every count is checked against the bytes left before anything is allocated,
/// every index against the point count, every coordinate for finiteness. Errors are
/// ParseError naming the file and the line (ASCII files, and a BINARY file's lines up to its
/// BINARY keyword) or the byte offset (the rest of a BINARY file).
#include <io/error.hpp>
#include <io/poly_data.hpp>

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace msk::io {

/// Reads the legacy VTK PolyData file at `path`; coordinates are multiplied by
/// options.length_unit_m (0.001 for files in mm) to give metres.
/// Throws IoError if the file cannot be read, ParseError if it is malformed or not PolyData.
PolyData read_vtk_legacy(const std::filesystem::path& path, const MeshReadOptions& options = {});

/// Parses a legacy VTK PolyData file held in memory; `name` is used in error messages only.
/// Same rules and exceptions as read_vtk_legacy (never IoError). Never reads outside `bytes`.
/// Both throw std::invalid_argument if options.length_unit_m is not positive and finite.
PolyData parse_vtk_legacy(std::span<const std::byte> bytes, const std::string& name,
                          const MeshReadOptions& options = {});

/// How write_vtk_legacy writes.
struct VtkWriteOptions {
  bool binary = true;              ///< BINARY (big-endian) or ASCII
  bool single_precision = false;   ///< points and arrays as float instead of double
  std::string title = "msk";       ///< the title line (truncated at 255 bytes, newlines replaced)
  double length_unit_m = 1.0;      ///< metres per file unit: coordinates are divided by it
};

/// Formats `data` as a legacy VTK 3.0 PolyData file: POINTS, POLYGONS (the triangles), and
/// POINT_DATA / CELL_DATA FIELD arrays when there are any (names with blanks or '%' are
/// %-escaped as VTK does). Doubles are written exactly (ASCII uses the shortest round-trip form).
/// Throws std::invalid_argument if the mesh fails check(), an array has no name or its size
/// does not match the point or triangle count times its components, or length_unit_m is not
/// positive and finite.
std::vector<std::byte> format_vtk_legacy(const PolyData& data, const VtkWriteOptions& options = {});

/// Writes format_vtk_legacy(data, options) to `path`. Throws what format_vtk_legacy throws and
/// IoError naming the file if it cannot be written.
void write_vtk_legacy(const std::filesystem::path& path, const PolyData& data, const VtkWriteOptions& options = {});

}  // namespace msk::io
