#pragma once
/// \file Mesh files by extension (case-insensitive): .vtk (legacy VTK), .vtp, .stl, .obj,
/// .ply and .off for reading; .vtp, .stl and .vtk for writing.
#include <io/poly_data.hpp>
#include <io/stl.hpp>
#include <io/vtk_legacy.hpp>
#include <io/vtp.hpp>

#include <filesystem>

namespace msk::io {

/// Reads the mesh at `path`, choosing the reader from its extension; coordinates are
/// multiplied by options.length_unit_m. Throws IoError for an unknown extension (naming it)
/// or an unreadable file, ParseError for malformed content, std::invalid_argument for a bad
/// unit.
PolyData read_mesh(const std::filesystem::path& path, const MeshReadOptions& options = {});

/// How write_mesh writes each format.
struct MeshWriteOptions {
  VtpWriteOptions vtp;
  StlWriteOptions stl;
  VtkWriteOptions vtk;
};

/// Writes `data` to `path` in the format its extension names: .vtp or .vtk (mesh and data
/// arrays) or .stl (mesh only; data arrays are dropped). Throws IoError for another extension
/// (naming it) or a write failure, std::invalid_argument for an inconsistent PolyData or bad
/// options.
void write_mesh(const std::filesystem::path& path, const PolyData& data, const MeshWriteOptions& options = {});

}  // namespace msk::io
