#pragma once
/// \file Object File Format (.off) in its ASCII form: an `OFF` keyword (also COFF, NOFF,
/// CNOFF, STOFF… whose extra per-vertex values are ignored), the vertex, face and edge
/// counts, one vertex per line, one face per line (`n i0 … in-1`, trailing colour values
/// ignored). `#` starts a comment. Faces are fan-triangulated. Binary, 4D and nD OFF are
/// rejected.
#include <io/error.hpp>
#include <io/poly_data.hpp>

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

namespace msk::io {

/// Reads a .off file; coordinates are multiplied by options.length_unit_m. Throws IoError
/// when the file cannot be read, ParseError (file and line) for malformed content, counts
/// the file cannot hold, non-finite coordinates or out-of-range indices,
/// std::invalid_argument for a bad unit.
PolyData read_off(const std::filesystem::path& path, const MeshReadOptions& options = {});

/// Parses OFF text held in memory; `name` is the file name errors carry. Throws as read_off
/// (without IoError).
PolyData parse_off(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options = {});

}  // namespace msk::io
