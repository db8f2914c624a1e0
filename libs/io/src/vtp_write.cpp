// VTK XML PolyData writer of triangle meshes: one Piece of triangles (Polys) with point and
// cell data, encoded by vtp_encode.cpp.
#include <io/vtp.hpp>

#include "mesh_bytes.hpp"
#include "vtp_encode.hpp"

#include <cstdint>
#include <limits>

namespace msk::io {

namespace {

using meshio::ByteSink;
using meshio::OutArray;

void check(const PolyData& data, const VtpWriteOptions& o) {
  meshio::check_write_options(o, "write_vtp");
  data.mesh.check();
  meshio::check_data_arrays(data.point_data, static_cast<uint64_t>(data.mesh.vertex_count()), "point", "write_vtp");
  meshio::check_data_arrays(data.cell_data, static_cast<uint64_t>(data.mesh.triangle_count()), "cell", "write_vtp");
}

// The triangles' connectivity and offsets (3, 6, 9, ...: Int32 while they fit).
std::vector<OutArray> polys_arrays(const geometry::TriangleMatrix& t) {
  const auto nt = static_cast<std::size_t>(t.rows());
  std::vector<OutArray> out;
  out.push_back({"connectivity", "Int32", 1, nt * 12, [&t, nt](ByteSink& s) { s.write(t.data(), nt * 12); }});
  const auto offset = [](std::size_t i) { return 3 * (i + 1); };
  if (3 * nt <= static_cast<std::size_t>(std::numeric_limits<int32_t>::max()))
    out.push_back(
        {"offsets", "Int32", 1, nt * 4, [nt, offset](ByteSink& s) { meshio::emit_converted<int32_t>(s, nt, offset); }});
  else
    out.push_back(
        {"offsets", "Int64", 1, nt * 8, [nt, offset](ByteSink& s) { meshio::emit_converted<int64_t>(s, nt, offset); }});
  return out;
}

meshio::OutPiece piece_of(const PolyData& data, const VtpWriteOptions& o) {
  meshio::OutPiece piece{.points = static_cast<uint64_t>(data.mesh.vertex_count()),
                         .polys = static_cast<uint64_t>(data.mesh.triangle_count())};
  piece.sections.push_back({"PointData", meshio::data_arrays(data.point_data)});
  piece.sections.push_back({"CellData", meshio::data_arrays(data.cell_data)});
  piece.sections.push_back({"Points", {meshio::points_array(data.mesh.vertices, o)}});
  piece.sections.push_back({"Polys", polys_arrays(data.mesh.triangles)});
  return piece;
}

}  // namespace

std::vector<std::byte> encode_vtp(const PolyData& data, const VtpWriteOptions& options) {
  std::vector<std::byte> out;
  meshio::VectorSink sink(out);
  check(data, options);
  meshio::write_piece(sink, piece_of(data, options), options);
  return out;
}

void write_vtp(const std::filesystem::path& path, const PolyData& data, const VtpWriteOptions& options) {
  check(data, options);  // before the file is created
  meshio::FileSink sink(path);
  meshio::write_piece(sink, piece_of(data, options), options);
  sink.close();
}

}  // namespace msk::io
