// VTK XML PolyData reader: splits off the appended section (raw bytes are not XML), parses
// the XML structure with tinyxml2, then decodes each Piece's arrays (vtp_array.cpp).
#include <io/vtp.hpp>

#include "mesh_build.hpp"  // max_vertices
#include "vtp_array.hpp"
#include "vtp_cells.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace msk::io {

namespace {

using meshio::VtpFile;
using tinyxml2::XMLElement;

// Points the file at the appended data and returns the XML without it.
std::string split_appended(meshio::Bytes bytes, VtpFile& file) {
  const std::string_view all = meshio::as_chars(bytes);
  const std::size_t tag = all.find("<AppendedData");
  if (tag == std::string_view::npos) return std::string(all);
  const std::size_t gt = all.find('>', tag);
  if (gt == std::string_view::npos)
    throw ParseError(file.name, Position::byte_offset, tag, "unterminated <AppendedData> tag");
  if (all[gt - 1] == '/') return std::string(all);  // <AppendedData/>: no data
  const std::size_t marker = all.find('_', gt);
  const std::size_t close = all.rfind("</AppendedData>");
  if (marker == std::string_view::npos || close == std::string_view::npos || close < marker)
    throw ParseError(file.name, Position::byte_offset, gt + 1,
                     "AppendedData needs a '_' marker followed by the data and </AppendedData>");
  for (std::size_t i = gt + 1; i < marker; ++i)
    if (all[i] != ' ' && all[i] != '\t' && all[i] != '\n' && all[i] != '\r')
      throw ParseError(file.name, Position::byte_offset, i, "unexpected text before the AppendedData '_' marker");
  file.has_appended = true;
  file.appended = bytes.subspan(marker + 1, close - marker - 1);
  file.appended_file_offset = marker + 1;
  std::string xml(all.substr(0, gt + 1));
  xml.append(all.substr(close));
  return xml;
}

void read_root(const XMLElement& root, VtpFile& file) {
  if (std::string_view(root.Name()) != "VTKFile") file.fail_at(root, "root element is not VTKFile");
  const char* type = root.Attribute("type");
  if (type == nullptr || std::string_view(type) != "PolyData") file.fail_at(root, "VTKFile type is not PolyData");
  const char* order = root.Attribute("byte_order");
  if (order != nullptr && std::string_view(order) == "BigEndian")
    file.big_endian = true;
  else if (order != nullptr && std::string_view(order) != "LittleEndian")
    file.fail_at(root, "byte_order must be LittleEndian or BigEndian");
  const char* header = root.Attribute("header_type");
  if (header != nullptr && std::string_view(header) == "UInt64")
    file.header64 = true;
  else if (header != nullptr && std::string_view(header) != "UInt32")
    file.fail_at(root, "header_type must be UInt32 or UInt64");
  const char* compressor = root.Attribute("compressor");
  if (compressor != nullptr && *compressor != '\0') {
    file.compressor_name = compressor;
    file.compressor =
        file.compressor_name == "vtkZLibDataCompressor" ? VtpFile::Compressor::zlib : VtpFile::Compressor::unsupported;
  }
  if (file.has_appended) {
    const XMLElement* app = root.FirstChildElement("AppendedData");
    if (app == nullptr) file.fail_at(root, "AppendedData is not a child of VTKFile");
    const char* enc = app->Attribute("encoding");
    if (enc != nullptr && std::string_view(enc) == "base64")
      file.appended_base64 = true;
    else if (enc == nullptr || std::string_view(enc) != "raw")
      file.fail_at(*app, "AppendedData encoding must be raw or base64");
  }
}

void collect_offsets(const XMLElement& el, VtpFile& file, int depth) {
  for (const XMLElement* c = el.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    const char* fmt = c->Attribute("format");
    if (std::string_view(c->Name()) == "DataArray" && fmt != nullptr && std::string_view(fmt) == "appended")
      file.appended_offsets.push_back(meshio::uint_attribute(file, *c, "offset", 0));
    if (depth < 8) collect_offsets(*c, file, depth + 1);
  }
}

// Data arrays of one PointData or CellData section (String and Bit arrays skipped).
std::vector<DataArray> read_data(const VtpFile& file, const XMLElement* section, const char* kind, uint64_t tuples) {
  std::vector<DataArray> out;
  if (section == nullptr) return out;
  int index = 0;
  for (const XMLElement* a = section->FirstChildElement("DataArray"); a != nullptr;
       a = a->NextSiblingElement("DataArray"), ++index) {
    const char* type = a->Attribute("type");
    if (type != nullptr && (std::string_view(type) == "String" || std::string_view(type) == "Bit")) continue;
    DataArray d;
    const char* name = a->Attribute("Name");
    d.name = name != nullptr ? name : "array" + std::to_string(index);
    const uint64_t comps = meshio::uint_attribute(file, *a, "NumberOfComponents", 1);
    if (comps == 0 || comps > 4096) file.fail_at(*a, std::string(kind) + " '" + d.name + "': bad NumberOfComponents");
    d.components = static_cast<int>(comps);
    uint64_t count = 0;
    if (!meshio::checked_mul(tuples, comps, count)) file.fail_at(*a, "array size overflows");
    d.values = meshio::decode_reals(file, *a, count, std::string(kind) + " '" + d.name + "'");
    out.push_back(std::move(d));
  }
  return out;
}

// Appends a later piece's arrays to the first piece's, matched by name and components.
void merge_arrays(const VtpFile& file, const XMLElement& piece, std::vector<DataArray>& into,
                  std::vector<DataArray> add, bool first) {
  if (first) {
    into = std::move(add);
    return;
  }
  if (add.size() != into.size()) file.fail_at(piece, "Piece has different data arrays from the first Piece");
  for (std::size_t i = 0; i < add.size(); ++i) {
    if (add[i].name != into[i].name || add[i].components != into[i].components)
      file.fail_at(piece, "Piece array '" + add[i].name + "' differs from the first Piece's");
    into[i].values.insert(into[i].values.end(), add[i].values.begin(), add[i].values.end());
  }
}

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
  VtpFile file;
  file.name = name;
  const std::string xml = split_appended(bytes, file);
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    file.fail_line(static_cast<uint64_t>(std::max(doc.ErrorLineNum(), 1)),
                   std::string("malformed XML: ") + doc.ErrorStr());
  const XMLElement* root = doc.RootElement();
  if (root == nullptr) file.fail_line(1, "no root element");
  read_root(*root, file);
  collect_offsets(*root, file, 0);
  std::sort(file.appended_offsets.begin(), file.appended_offsets.end());
  file.appended_offsets.erase(std::unique(file.appended_offsets.begin(), file.appended_offsets.end()),
                              file.appended_offsets.end());
  const XMLElement* poly = root->FirstChildElement("PolyData");
  if (poly == nullptr) file.fail_at(*root, "VTKFile has no PolyData element");

  // Bound of the cell data repeated for triangles: twice zlib's largest expansion of the file.
  const uint64_t expand_limit = uint64_t{2 * 1032} * bytes.size() + (uint64_t{1} << 20);
  PolyData out;
  std::vector<geometry::VertexMatrix> points;
  std::vector<geometry::TriangleMatrix> triangles;
  uint64_t base = 0;
  for (const XMLElement* piece = poly->FirstChildElement("Piece"); piece != nullptr;
       piece = piece->NextSiblingElement("Piece")) {
    const uint64_t np = meshio::uint_attribute(file, *piece, "NumberOfPoints", 0);
    const uint64_t nverts = meshio::uint_attribute(file, *piece, "NumberOfVerts", 0);
    const uint64_t nlines = meshio::uint_attribute(file, *piece, "NumberOfLines", 0);
    const uint64_t nstrips = meshio::uint_attribute(file, *piece, "NumberOfStrips", 0);
    const uint64_t npolys = meshio::uint_attribute(file, *piece, "NumberOfPolys", 0);
    if (np > meshio::max_vertices - base) file.fail_at(*piece, "too many points (" + std::to_string(np) + ")");
    uint64_t ncells = 0;
    if (!meshio::checked_add(nverts, nlines, ncells) || !meshio::checked_add(ncells, npolys, ncells) ||
        !meshio::checked_add(ncells, nstrips, ncells))
      file.fail_at(*piece, "cell counts overflow");
    geometry::VertexMatrix v(static_cast<Eigen::Index>(0), 3);
    if (np > 0) {
      const XMLElement* pts = piece->FirstChildElement("Points");
      const XMLElement* arr = pts != nullptr ? pts->FirstChildElement("DataArray") : nullptr;
      if (arr == nullptr)
        file.fail_at(*piece, "Piece declares " + std::to_string(np) + " points but has no Points DataArray");
      if (meshio::uint_attribute(file, *arr, "NumberOfComponents", 1) != 3)
        file.fail_at(*arr, "Points must have NumberOfComponents=\"3\"");
      const meshio::ArrayData xyz = meshio::open_array(file, *arr, np * 3, "Points", false);
      v.resize(static_cast<Eigen::Index>(np), 3);  // after open_array checked the data holds np points
      xyz.to_reals(v.data());
      for (Eigen::Index i = 0; i < v.size(); ++i)
        if (!std::isfinite(v.data()[i]))
          file.fail_at(*arr, "Points: coordinate " + std::to_string(i % 3) + " of point " + std::to_string(i / 3) +
                                 " is not finite");
    }
    const meshio::Cells polys = meshio::read_cells(file, *piece, "Polys", npolys);
    const meshio::Cells strips = meshio::read_cells(file, *piece, "Strips", nstrips);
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
    meshio::triangulate(file, polys, strips, np, nverts + nlines, t, want_source ? &source : nullptr);
    if (base != 0) t.array() += static_cast<int32_t>(base);
    const bool first = points.empty();
    merge_arrays(file, *piece, out.point_data, read_data(file, piece->FirstChildElement("PointData"), "PointData", np),
                 first);
    merge_arrays(file, *piece, out.cell_data,
                 expand_cells(file, cell_data, read_data(file, cell_data, "CellData", ncells), source, expand_limit),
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
