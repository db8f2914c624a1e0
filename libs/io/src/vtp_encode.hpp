#pragma once
// The VTK XML PolyData writer's shared part: arrays described by their XML attributes and a
// function emitting their raw bytes, grouped in the sections of one Piece, written appended
// (raw or base64) or inline (base64), optionally in zlib blocks. write_vtp (triangles) and
// write_vtp_lines (polylines) describe their Piece and hand it here.
#include <io/poly_data.hpp>
#include <io/vtp.hpp>

#include "mesh_bytes.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace msk::io::meshio {

/// One array to write: its XML description and a function writing its raw bytes.
struct OutArray {
  std::string name;
  const char* type;
  int components;
  uint64_t bytes;
  std::function<void(ByteSink&)> emit;
};

/// A section of the Piece (PointData, CellData, Points, Lines, Polys) and its arrays, in order.
struct OutSection {
  const char* tag;
  std::vector<OutArray> arrays;
};

/// One Piece: its cell counts and its sections (written in order, empty ones skipped).
struct OutPiece {
  uint64_t points = 0;
  uint64_t lines = 0;
  uint64_t polys = 0;
  std::vector<OutSection> sections;
};

/// Writes n values produced by value(i), converted to T, in chunks.
template <class T, class F>
void emit_converted(ByteSink& sink, std::size_t n, F value) {
  constexpr std::size_t chunk = 8192;
  T buf[chunk];
  for (std::size_t i = 0; i < n; i += chunk) {
    const std::size_t m = std::min(chunk, n - i);
    for (std::size_t k = 0; k < m; ++k) {
      if constexpr (std::is_same_v<T, float>)
        buf[k] = narrow_float(value(i + k));
      else
        buf[k] = static_cast<T>(value(i + k));
    }
    sink.write(buf, m * sizeof(T));
  }
}

/// Throws std::invalid_argument (prefixed by `where`) for a bad length unit, block size or
/// zlib level.
void check_write_options(const VtpWriteOptions& o, const char* where);

/// Throws std::invalid_argument (prefixed by `where`) unless every array has a unique, non-empty
/// name and tuples × components values. `kind` is "point" or "cell".
void check_data_arrays(const std::vector<DataArray>& arrays, uint64_t tuples, const char* kind, const char* where);

/// The arrays as Float64 OutArrays referring to (not copying) their values.
std::vector<OutArray> data_arrays(const std::vector<DataArray>& arrays);

/// The Points array of `v` (m) in the file's unit and precision, referring to `v`.
OutArray points_array(const geometry::VertexMatrix& v, const VtpWriteOptions& o);

/// Writes the whole file holding `piece`; `o` is already checked. Throws std::invalid_argument
/// when an array exceeds 4 GiB with UInt32 headers, whatever `sink` throws.
void write_piece(ByteSink& sink, const OutPiece& piece, const VtpWriteOptions& o);

}  // namespace msk::io::meshio
