#pragma once
/// \file STL files, ASCII and binary. STL stores each triangle with its own three corners;
/// the readers merge corners with identical coordinates (exact comparison, -0 == +0) into
/// shared vertices, numbered in order of first appearance. Facet normals are ignored.
#include <io/error.hpp>
#include <io/poly_data.hpp>

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace msk::io {

/// Reads an ASCII or binary .stl (binary when the size matches the triangle count at byte
/// 80, ASCII when the file starts with "solid" and holds no NUL byte). Coordinates are
/// multiplied by options.length_unit_m. The result has no point or cell data.
/// Throws IoError when the file cannot be read, ParseError (file and line or byte offset)
/// for malformed content or non-finite coordinates, std::invalid_argument for a bad unit.
PolyData read_stl(const std::filesystem::path& path, const MeshReadOptions& options = {});

/// Parses STL bytes held in memory; `name` is the file name errors carry. Throws as read_stl
/// (without IoError).
PolyData parse_stl(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options = {});

/// How write_stl writes a file.
struct StlWriteOptions {
  /// Metres per file unit: coordinates are divided by it (0.001 writes millimetres).
  double length_unit_m = 1.0;
  /// Up to 80 characters for the header; must not start with "solid" (readers would take
  /// the file for ASCII).
  std::string header = "msk binary STL";
};

/// The bytes of a binary STL of `mesh` (float32 coordinates, unit facet normals, zero for
/// degenerate triangles). Throws std::invalid_argument for an invalid mesh
/// (TriangleMesh::check) or bad options.
std::vector<std::byte> encode_stl(const geometry::TriangleMesh& mesh, const StlWriteOptions& options = {});

/// Writes `mesh` to `path` as a binary STL (see encode_stl). Throws IoError when the file
/// cannot be written, std::invalid_argument as encode_stl.
void write_stl(const std::filesystem::path& path, const geometry::TriangleMesh& mesh,
               const StlWriteOptions& options = {});

}  // namespace msk::io
