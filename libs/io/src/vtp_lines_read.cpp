// VTK XML PolyData reader of polylines: the file opened by vtp_document.cpp, each Piece's
// Lines cells (vtp_cells.cpp) and the lines' share of its cell data.
#include <io/vtp.hpp>

#include "vtp_cells.hpp"
#include "vtp_document.hpp"

#include <algorithm>

namespace msk::io {

namespace {

using meshio::VtpFile;
using tinyxml2::XMLElement;

// Appends the piece's lines to `out`, their indices checked against the piece's `np` points and
// shifted by `base` (the points of the pieces before).
void append_lines(const VtpFile& file, const meshio::Cells& cells, uint64_t np, uint64_t base,
                  std::vector<std::vector<int64_t>>& out) {
  std::vector<int32_t> conn(cells.connectivity.size());  // open_array checked the file holds them
  int64_t bad = 0;
  const uint64_t at = cells.connectivity.to_indices(conn.data(), static_cast<int64_t>(np), bad);
  if (at != cells.connectivity.size())
    file.fail_at(*cells.connectivity_el, cells.label + ": entry " + std::to_string(at) + " refers to point " +
                                             std::to_string(bad) + " of " + std::to_string(np));
  out.reserve(out.size() + cells.offsets.size());
  int64_t start = 0;
  for (const int64_t end : cells.offsets) {
    std::vector<int64_t> line(static_cast<std::size_t>(end - start));
    for (int64_t k = start; k < end; ++k)
      line[static_cast<std::size_t>(k - start)] = conn[static_cast<std::size_t>(k)] + static_cast<int64_t>(base);
    out.push_back(std::move(line));
    start = end;
  }
}

// The lines' tuples of each cell array (cells are ordered verts, lines, polys, strips).
std::vector<DataArray> lines_share(std::vector<DataArray> cells, const meshio::PieceCounts& n) {
  for (DataArray& d : cells) {
    const auto c = static_cast<std::ptrdiff_t>(d.components);
    const auto first = d.values.begin() + static_cast<std::ptrdiff_t>(n.verts) * c;
    d.values = std::vector<double>(first, first + static_cast<std::ptrdiff_t>(n.lines) * c);
  }
  return cells;
}

geometry::VertexMatrix concatenate(std::vector<geometry::VertexMatrix> pieces) {
  if (pieces.size() == 1) return std::move(pieces[0]);
  Eigen::Index rows = 0;
  for (const auto& p : pieces) rows += p.rows();
  geometry::VertexMatrix out(rows, 3);
  rows = 0;
  for (const auto& p : pieces) {
    out.middleRows(rows, p.rows()) = p;
    rows += p.rows();
  }
  return out;
}

}  // namespace

PolyLines parse_vtp_lines(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "parse_vtp_lines");
  meshio::VtpDocument doc;
  meshio::open_vtp(bytes, name, doc);
  const VtpFile& file = doc.file;
  PolyLines out;
  std::vector<geometry::VertexMatrix> points;
  uint64_t base = 0;
  for (const XMLElement* piece = doc.poly->FirstChildElement("Piece"); piece != nullptr;
       piece = piece->NextSiblingElement("Piece")) {
    const meshio::PieceCounts n = meshio::piece_counts(file, *piece, base);
    geometry::VertexMatrix v = meshio::read_points(file, *piece, n.points);
    append_lines(file, meshio::read_cells(file, *piece, "Lines", n.lines), n.points, base, out.lines);
    const bool first = points.empty();
    meshio::merge_arrays(file, *piece, out.point_data,
                         meshio::read_data(file, piece->FirstChildElement("PointData"), "PointData", n.points), first);
    meshio::merge_arrays(
        file, *piece, out.cell_data,
        lines_share(meshio::read_data(file, piece->FirstChildElement("CellData"), "CellData", n.cells), n), first);
    points.push_back(std::move(v));
    base += n.points;
  }
  out.points = points.empty() ? geometry::VertexMatrix(0, 3) : concatenate(std::move(points));
  if (options.length_unit_m != 1.0) out.points *= options.length_unit_m;
  return out;
}

PolyLines read_vtp_lines(const std::filesystem::path& path, const MeshReadOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "read_vtp_lines");
  const meshio::FileBytes file(path);
  return parse_vtp_lines(file.bytes(), path.string(), options);
}

}  // namespace msk::io
