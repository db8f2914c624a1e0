#pragma once
/// \file Marker trials by extension (case-insensitive): .c3d and .trc.
#include <io/marker_trial.hpp>

#include <filesystem>

namespace msk::io {

/// Reads the marker trial at `path` with the C3D or the TRC reader, as its extension says.
/// \throws std::invalid_argument naming the file for another extension; what read_c3d and
///   read_trc throw (IoError, ParseError naming the file and offset).
MarkerTrial read_marker_file(const std::filesystem::path& path);

}  // namespace msk::io
