#pragma once
/// \file Stanford PLY: ascii, binary_little_endian and binary_big_endian. The `vertex`
/// element's x, y, z (any numeric type) and the `face` element's `vertex_indices` (or
/// `vertex_index`) list (any integer count and index types) are read; every other
/// property and element is skipped. Faces are fan-triangulated.
#include <io/error.hpp>
#include <io/poly_data.hpp>

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

namespace msk::io {

/// Reads a .ply file; coordinates are multiplied by options.length_unit_m. Throws IoError
/// when the file cannot be read, ParseError (file and header line, data line for ascii, or
/// byte offset for binary) for a bad header, truncated data, non-finite coordinates or
/// out-of-range indices, std::invalid_argument for a bad unit.
PolyData read_ply(const std::filesystem::path& path, const MeshReadOptions& options = {});

/// Parses PLY bytes held in memory; `name` is the file name errors carry. Throws as read_ply
/// (without IoError).
PolyData parse_ply(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options = {});

}  // namespace msk::io
