#pragma once
/// \file VTK XML PolyData (.vtp) files and ParaView collections (.pvd), after VTK's "XML File
/// Formats" specification.
///
/// Reading covers DataArray formats ascii, binary (inline base64) and appended (raw or base64
/// encoding), UInt32 and UInt64 binary headers, vtkZLibDataCompressor blocks, both byte orders
/// and every numeric type (Int8…UInt64, Float32, Float64). Polys are fan-triangulated and
/// Strips triangulated (polygons of fewer than three points give no triangle); Verts and
/// Lines are skipped. Cell data of a polygon or strip is repeated for each of its triangles
/// (polys first, then strips, as the triangles are ordered). Several Pieces are concatenated.
/// Point and cell data arrays of type String or Bit are skipped.
///
/// Polylines (read_vtp_lines, write_vtp_lines) are the Lines cells of the same files, in the
/// same encodings; there Verts, Polys and Strips are skipped (and their cell data tuples).
#include <io/error.hpp>
#include <io/poly_data.hpp>

#include <cstddef>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace msk::io {

/// Precision of the Points array of a written file.
enum class PointPrecision { float32, float64 };

/// Where a written file keeps its binary data.
enum class VtpEncoding {
  appended_raw,     ///< one `<AppendedData encoding="raw">` section (not valid XML; smallest, fastest)
  appended_base64,  ///< one `<AppendedData encoding="base64">` section (valid XML)
  inline_base64,    ///< each DataArray holds its base64 data (format="binary")
};

/// How write_vtp / encode_vtp write a file.
struct VtpWriteOptions {
  /// zlib-compress every array in blocks (compressor="vtkZLibDataCompressor").
  bool compress = false;
  /// zlib level, 1 (fastest) … 9 (smallest); -1 is zlib's default (6).
  int zlib_level = 1;
  /// Uncompressed bytes per compressed block (VTK's default is 32 KiB). Must be > 0.
  std::size_t block_size = 32768;
  /// Float64 keeps coordinates exactly; Float32 halves the Points array.
  PointPrecision point_precision = PointPrecision::float64;
  VtpEncoding encoding = VtpEncoding::appended_raw;
  /// UInt64 (version 1.0, VTK ≥ 6) or, when false, UInt32 headers (version 0.1, any VTK).
  bool header_uint64 = true;
  /// Metres per file unit: coordinates are divided by it (0.001 writes millimetres).
  double length_unit_m = 1.0;
};

/// Reads a .vtp file. Coordinates are multiplied by options.length_unit_m.
/// Throws IoError when the file cannot be read, ParseError (naming the file and the line or
/// byte offset) for any malformed content, std::invalid_argument when length_unit_m is not
/// finite and positive.
PolyData read_vtp(const std::filesystem::path& path, const MeshReadOptions& options = {});

/// Parses the bytes of a .vtp file held in memory; `name` is the file name errors carry.
/// Throws ParseError for malformed content (hostile input is safe: every size is checked
/// against the bytes present before anything is allocated), std::invalid_argument for a bad
/// length_unit_m.
PolyData parse_vtp(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options = {});

/// The bytes of a .vtp file holding `data` (coordinates in metres, divided by
/// options.length_unit_m). Point data arrays must hold vertex_count × components values and
/// cell data arrays triangle_count × components; all are written as Float64.
/// Throws std::invalid_argument for an inconsistent PolyData (see TriangleMesh::check, array
/// sizes, empty or duplicate names) or bad options.
std::vector<std::byte> encode_vtp(const PolyData& data, const VtpWriteOptions& options = {});

/// Writes `data` to `path` as encode_vtp does, streaming (uncompressed arrays are written
/// without an intermediate copy). Throws IoError when the file cannot be written (a partial
/// file may remain), std::invalid_argument as encode_vtp.
void write_vtp(const std::filesystem::path& path, const PolyData& data, const VtpWriteOptions& options = {});

/// Reads the points and Lines cells (with their point and cell data) of a .vtp file.
/// Coordinates are multiplied by options.length_unit_m. Several Pieces are concatenated (line
/// indices shifted to the concatenated points).
/// Throws IoError when the file cannot be read, ParseError (naming the file and the line or
/// byte offset) for malformed content, std::invalid_argument when length_unit_m is not finite
/// and positive.
PolyLines read_vtp_lines(const std::filesystem::path& path, const MeshReadOptions& options = {});

/// Parses the polylines of a .vtp file held in memory; `name` is the file name errors carry.
/// Throws ParseError for malformed content (hostile input is safe: every size is checked
/// against the bytes present before anything is allocated), std::invalid_argument for a bad
/// length_unit_m.
PolyLines parse_vtp_lines(std::span<const std::byte> bytes, const std::string& name,
                          const MeshReadOptions& options = {});

/// The bytes of a .vtp file holding the polylines `data` as Lines cells (coordinates in metres,
/// divided by options.length_unit_m; connectivity and offsets Int32 while they fit, else Int64).
/// Point data arrays must hold points.rows() × components values and cell data arrays
/// lines.size() × components; all are written as Float64.
/// Throws std::invalid_argument for a non-finite coordinate, a line index outside the points,
/// bad array sizes, empty or duplicate names, or bad options.
std::vector<std::byte> encode_vtp_lines(const PolyLines& data, const VtpWriteOptions& options = {});

/// Writes the polylines `data` to `path` as encode_vtp_lines does, streaming. Throws IoError
/// when the file cannot be written (a partial file may remain), std::invalid_argument as
/// encode_vtp_lines (before the file is created).
void write_vtp_lines(const std::filesystem::path& path, const PolyLines& data, const VtpWriteOptions& options = {});

/// One dataset of a .pvd collection: the file (relative to the .pvd's folder, or absolute)
/// shown at `timestep` (seconds, or any unit the series uses).
struct PvdEntry {
  double timestep = 0.0;
  std::filesystem::path file;
  /// Piece index when one timestep has several files.
  int part = 0;
  bool operator==(const PvdEntry&) const = default;
};

/// Writes a ParaView collection (VTKFile type="Collection") listing `entries` in order, so a
/// frame series opens as one time-varying dataset. Timesteps are written to round-trip
/// exactly. Throws IoError when the file cannot be written, std::invalid_argument for a
/// non-finite timestep.
void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries);

/// The bookkeeping of time series of VTP files for ParaView: series `name`'s frame `index`
/// is the file <dir>/<name>/<index>.vtp, and finish() writes <dir>/<name>.pvd for every
/// series, its frames in index order whatever order they were added in (so a series written
/// from several threads or streams is the same file every time). Not thread-safe.
class PvdSeries {
 public:
  /// \param dir the folder of the .pvd files and of one subfolder per series.
  explicit PvdSeries(std::filesystem::path dir);
  /// Records frame `index` of series `name`, shown at `timestep` (s), creates its folder and
  /// returns the path the caller writes the frame to. A frame added again replaces the entry.
  /// \throws std::invalid_argument for an empty name, one holding '/', or a non-finite
  ///   timestep; std::filesystem::filesystem_error when the folder cannot be created.
  std::filesystem::path add(const std::string& name, uint64_t index, double timestep);
  /// Writes (or rewrites) every series' .pvd; returns their paths in name order.
  /// \throws IoError when one cannot be written.
  std::vector<std::filesystem::path> finish() const;
  /// Frames recorded per series.
  std::map<std::string, size_t> frame_counts() const;

 private:
  std::filesystem::path dir_;
  std::map<std::string, std::map<uint64_t, double>> series_;  ///< name -> index -> timestep
};

/// Reads a .pvd collection's DataSet entries in file order (file paths as written).
/// Throws IoError when the file cannot be read, ParseError for malformed XML, a missing
/// `file` attribute or a bad `timestep`.
std::vector<PvdEntry> read_pvd(const std::filesystem::path& path);

}  // namespace msk::io
