// VTK XML PolyData writer of polylines: one Piece of Lines cells with point and cell data,
// encoded by vtp_encode.cpp.
#include <io/vtp.hpp>

#include "mesh_bytes.hpp"
#include "vtp_encode.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace msk::io {

namespace {

using meshio::ByteSink;
using meshio::OutArray;

constexpr const char* kWhere = "write_vtp_lines";

void check_geometry(const PolyLines& d) {
  const geometry::VertexMatrix& v = d.points;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v.data()[i]))
      throw std::invalid_argument(std::string(kWhere) + ": coordinate " + std::to_string(i % 3) + " of point " +
                                  std::to_string(i / 3) + " is not finite");
  const int64_t np = v.rows();
  for (std::size_t l = 0; l < d.lines.size(); ++l)
    for (std::size_t k = 0; k < d.lines[l].size(); ++k)
      if (d.lines[l][k] < 0 || d.lines[l][k] >= np)
        throw std::invalid_argument(std::string(kWhere) + ": point " + std::to_string(k) + " of line " +
                                    std::to_string(l) + " refers to point " + std::to_string(d.lines[l][k]) + " of " +
                                    std::to_string(np));
}

void check(const PolyLines& d, const VtpWriteOptions& o) {
  meshio::check_write_options(o, kWhere);
  check_geometry(d);
  meshio::check_data_arrays(d.point_data, static_cast<uint64_t>(d.points.rows()), "point", kWhere);
  meshio::check_data_arrays(d.cell_data, d.lines.size(), "cell", kWhere);
}

// Writes every line's indices, converted to T, in chunks.
template <class T>
void emit_connectivity(ByteSink& s, const std::vector<std::vector<int64_t>>& lines) {
  constexpr std::size_t chunk = 8192;
  std::vector<T> buf;
  buf.reserve(chunk);
  for (const auto& line : lines)
    for (const int64_t i : line) {
      buf.push_back(static_cast<T>(i));
      if (buf.size() == chunk) {
        s.write(buf.data(), buf.size() * sizeof(T));
        buf.clear();
      }
    }
  if (!buf.empty()) s.write(buf.data(), buf.size() * sizeof(T));
}

template <class T>
OutArray connectivity_array(const std::vector<std::vector<int64_t>>& lines, uint64_t total, const char* type) {
  return {"connectivity", type, 1, total * sizeof(T), [&lines](ByteSink& s) { emit_connectivity<T>(s, lines); }};
}

// Offsets: the running count of points, one per line.
template <class T>
OutArray offsets_array(const std::vector<std::vector<int64_t>>& lines, const char* type) {
  return {"offsets", type, 1, lines.size() * sizeof(T), [&lines](ByteSink& s) {
            T end = 0;
            meshio::emit_converted<T>(s, lines.size(),
                                      [&](std::size_t i) { return end += static_cast<T>(lines[i].size()); });
          }};
}

// The lines' connectivity and offsets, Int32 while the values fit, else Int64.
std::vector<OutArray> lines_arrays(const PolyLines& d) {
  uint64_t total = 0;
  for (const auto& l : d.lines) total += l.size();
  constexpr auto max32 = static_cast<uint64_t>(std::numeric_limits<int32_t>::max());
  std::vector<OutArray> out;
  if (static_cast<uint64_t>(d.points.rows()) <= max32)
    out.push_back(connectivity_array<int32_t>(d.lines, total, "Int32"));
  else
    out.push_back(connectivity_array<int64_t>(d.lines, total, "Int64"));
  if (total <= max32)
    out.push_back(offsets_array<int32_t>(d.lines, "Int32"));
  else
    out.push_back(offsets_array<int64_t>(d.lines, "Int64"));
  return out;
}

meshio::OutPiece piece_of(const PolyLines& d, const VtpWriteOptions& o) {
  meshio::OutPiece piece{.points = static_cast<uint64_t>(d.points.rows()), .lines = d.lines.size()};
  piece.sections.push_back({"PointData", meshio::data_arrays(d.point_data)});
  piece.sections.push_back({"CellData", meshio::data_arrays(d.cell_data)});
  piece.sections.push_back({"Points", {meshio::points_array(d.points, o)}});
  piece.sections.push_back({"Lines", lines_arrays(d)});
  return piece;
}

}  // namespace

std::vector<std::byte> encode_vtp_lines(const PolyLines& data, const VtpWriteOptions& options) {
  std::vector<std::byte> out;
  meshio::VectorSink sink(out);
  check(data, options);
  meshio::write_piece(sink, piece_of(data, options), options);
  return out;
}

void write_vtp_lines(const std::filesystem::path& path, const PolyLines& data, const VtpWriteOptions& options) {
  check(data, options);  // before the file is created
  meshio::FileSink sink(path);
  meshio::write_piece(sink, piece_of(data, options), options);
  sink.close();
}

}  // namespace msk::io
