// VTK XML PolyData reader of triangle meshes: the file opened by vtp_document.cpp, each
// Piece's Polys and Strips triangulated (vtp_cells.cpp), its cell data repeated per triangle.
#include <io/vtp.hpp>

#include "vtp_array.hpp"
#include "vtp_cells.hpp"
#include "vtp_document.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace msk::io {

namespace {

using meshio::VtpFile;
using tinyxml2::XMLElement;

// Repeats cell tuples for the triangles each cell became. A polygon of many points with a
// wide array could multiply a small file many times over: the result may hold at most
// `limit` bytes.
std::vector<DataArray> expand_cells(const VtpFile& file, const XMLElement* section, std::vector<DataArray> cells,
                                    const std::vector<uint64_t>& source, uint64_t limit) {
  for (DataArray& d : cells) {
    const auto c = static_cast<std::size_t>(d.components);
    if (source.size() > limit / 8 / c)
      file.fail_at(*section, "CellData '" + d.name + "': repeating it for " + std::to_string(source.size()) +
                                 " triangles exceeds what the file can plausibly hold");
    std::vector<double> v(source.size() * c);
    for (std::size_t t = 0; t < source.size(); ++t)
      std::copy_n(d.values.begin() + static_cast<std::ptrdiff_t>(source[t] * c), c,
                  v.begin() + static_cast<std::ptrdiff_t>(t * c));
    d.values = std::move(v);
  }
  return cells;
}

}  // namespace

PolyData parse_vtp(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "parse_vtp");
  meshio::VtpDocument doc;
  meshio::open_vtp(bytes, name, doc);
  const VtpFile& file = doc.file;
  // Bound of the cell data repeated for triangles: twice zlib's largest expansion of the file.
  const uint64_t expand_limit = uint64_t{2 * 1032} * bytes.size() + (uint64_t{1} << 20);
  PolyData out;
  std::vector<geometry::VertexMatrix> points;
  std::vector<geometry::TriangleMatrix> triangles;
  uint64_t base = 0;
  for (const XMLElement* piece = doc.poly->FirstChildElement("Piece"); piece != nullptr;
       piece = piece->NextSiblingElement("Piece")) {
    const meshio::PieceCounts n = meshio::piece_counts(file, *piece, base);
    const uint64_t np = n.points;
    geometry::VertexMatrix v = meshio::read_points(file, *piece, np);
    const meshio::Cells polys = meshio::read_cells(file, *piece, "Polys", n.polys);
    const meshio::Cells strips = meshio::read_cells(file, *piece, "Strips", n.strips);
    geometry::TriangleMatrix t(static_cast<Eigen::Index>(polys.triangles() + strips.triangles()), 3);
    const XMLElement* cell_data = piece->FirstChildElement("CellData");
    const bool want_source = cell_data != nullptr && cell_data->FirstChildElement("DataArray") != nullptr;
    if (want_source)  // refuse before triangulating what expand_cells would refuse anyway
      for (const XMLElement* a = cell_data->FirstChildElement("DataArray"); a != nullptr;
           a = a->NextSiblingElement("DataArray"))
        if (static_cast<uint64_t>(t.rows()) >
            expand_limit / 8 / std::max<uint64_t>(1, meshio::uint_attribute(file, *a, "NumberOfComponents", 1)))
          file.fail_at(*a, "CellData: repeating it for " + std::to_string(t.rows()) +
                               " triangles exceeds what the file can plausibly hold");
    std::vector<uint64_t> source;  // cell tuple of each triangle of this piece, when there is cell data
    meshio::triangulate(file, polys, strips, np, n.verts + n.lines, t, want_source ? &source : nullptr);
    if (base != 0) t.array() += static_cast<int32_t>(base);
    const bool first = points.empty();
    meshio::merge_arrays(file, *piece, out.point_data,
                         meshio::read_data(file, piece->FirstChildElement("PointData"), "PointData", np), first);
    meshio::merge_arrays(
        file, *piece, out.cell_data,
        expand_cells(file, cell_data, meshio::read_data(file, cell_data, "CellData", n.cells), source, expand_limit),
        first);
    points.push_back(std::move(v));
    triangles.push_back(std::move(t));
    base += np;
  }
  if (points.size() == 1) {
    out.mesh.vertices = std::move(points[0]);
    out.mesh.triangles = std::move(triangles[0]);
  } else {
    Eigen::Index nv = 0, nt = 0;
    for (std::size_t i = 0; i < points.size(); ++i) nv += points[i].rows(), nt += triangles[i].rows();
    out.mesh.vertices.resize(nv, 3);
    out.mesh.triangles.resize(nt, 3);
    nv = nt = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      out.mesh.vertices.middleRows(nv, points[i].rows()) = points[i];
      out.mesh.triangles.middleRows(nt, triangles[i].rows()) = triangles[i];
      nv += points[i].rows(), nt += triangles[i].rows();
    }
  }
  if (options.length_unit_m != 1.0) out.mesh.vertices *= options.length_unit_m;
  return out;
}

PolyData read_vtp(const std::filesystem::path& path, const MeshReadOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "read_vtp");
  const meshio::FileBytes file(path);
  return parse_vtp(file.bytes(), path.string(), options);
}

}  // namespace msk::io
