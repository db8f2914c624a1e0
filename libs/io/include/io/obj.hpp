#pragma once
/// \file Wavefront OBJ geometry: `v x y z [w]` vertices (extra values such as colours are
/// ignored) and `f` faces with `v`, `v/vt`, `v//vn` or `v/vt/vn` corners, 1-based or negative
/// (relative) indices, n-gons fan-triangulated. Texture and normal references are checked
/// against the `vt` / `vn` counts and otherwise ignored; lines, points, groups, materials,
/// smoothing groups and free-form statements are skipped.
#include <io/error.hpp>
#include <io/poly_data.hpp>

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

namespace msk::io {

/// Reads a .obj file; coordinates are multiplied by options.length_unit_m. A face may only
/// refer to vertices defined on earlier lines. Throws IoError when the file cannot be read,
/// ParseError (file and line) for malformed numbers, non-finite coordinates or out-of-range
/// indices, std::invalid_argument for a bad unit.
PolyData read_obj(const std::filesystem::path& path, const MeshReadOptions& options = {});

/// Parses OBJ text held in memory; `name` is the file name errors carry. Throws as read_obj
/// (without IoError).
PolyData parse_obj(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options = {});

}  // namespace msk::io
