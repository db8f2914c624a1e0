// The shared part of the VTK XML PolyData readers (see vtp_document.hpp): splits off the
// appended section (raw bytes are not XML), parses the XML structure with tinyxml2, then
// decodes a Piece's Points and data arrays (vtp_array.cpp).
#include "vtp_document.hpp"

#include "mesh_build.hpp"  // max_vertices

#include <algorithm>
#include <cmath>
#include <string_view>

namespace msk::io::meshio {

namespace {

using tinyxml2::XMLElement;

// Points the file at the appended data and returns the XML without it.
std::string split_appended(Bytes bytes, VtpFile& file) {
  const std::string_view all = as_chars(bytes);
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
      file.appended_offsets.push_back(uint_attribute(file, *c, "offset", 0));
    if (depth < 8) collect_offsets(*c, file, depth + 1);
  }
}

}  // namespace

void open_vtp(Bytes bytes, const std::string& name, VtpDocument& out) {
  VtpFile& file = out.file;
  file.name = name;
  const std::string xml = split_appended(bytes, file);
  if (out.doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    file.fail_line(static_cast<uint64_t>(std::max(out.doc.ErrorLineNum(), 1)),
                   std::string("malformed XML: ") + out.doc.ErrorStr());
  const XMLElement* root = out.doc.RootElement();
  if (root == nullptr) file.fail_line(1, "no root element");
  read_root(*root, file);
  collect_offsets(*root, file, 0);
  std::sort(file.appended_offsets.begin(), file.appended_offsets.end());
  file.appended_offsets.erase(std::unique(file.appended_offsets.begin(), file.appended_offsets.end()),
                              file.appended_offsets.end());
  out.poly = root->FirstChildElement("PolyData");
  if (out.poly == nullptr) file.fail_at(*root, "VTKFile has no PolyData element");
}

PieceCounts piece_counts(const VtpFile& file, const XMLElement& piece, uint64_t points_before) {
  PieceCounts c{.points = uint_attribute(file, piece, "NumberOfPoints", 0),
                .verts = uint_attribute(file, piece, "NumberOfVerts", 0),
                .lines = uint_attribute(file, piece, "NumberOfLines", 0),
                .strips = uint_attribute(file, piece, "NumberOfStrips", 0),
                .polys = uint_attribute(file, piece, "NumberOfPolys", 0)};
  if (c.points > max_vertices - points_before)
    file.fail_at(piece, "too many points (" + std::to_string(c.points) + ")");
  if (!checked_add(c.verts, c.lines, c.cells) || !checked_add(c.cells, c.polys, c.cells) ||
      !checked_add(c.cells, c.strips, c.cells))
    file.fail_at(piece, "cell counts overflow");
  return c;
}

geometry::VertexMatrix read_points(const VtpFile& file, const XMLElement& piece, uint64_t np) {
  geometry::VertexMatrix v(static_cast<Eigen::Index>(0), 3);
  if (np == 0) return v;
  const XMLElement* pts = piece.FirstChildElement("Points");
  const XMLElement* arr = pts != nullptr ? pts->FirstChildElement("DataArray") : nullptr;
  if (arr == nullptr)
    file.fail_at(piece, "Piece declares " + std::to_string(np) + " points but has no Points DataArray");
  if (uint_attribute(file, *arr, "NumberOfComponents", 1) != 3)
    file.fail_at(*arr, "Points must have NumberOfComponents=\"3\"");
  const ArrayData xyz = open_array(file, *arr, np * 3, "Points", false);
  v.resize(static_cast<Eigen::Index>(np), 3);  // after open_array checked the data holds np points
  xyz.to_reals(v.data());
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v.data()[i]))
      file.fail_at(*arr, "Points: coordinate " + std::to_string(i % 3) + " of point " + std::to_string(i / 3) +
                             " is not finite");
  return v;
}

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
    const uint64_t comps = uint_attribute(file, *a, "NumberOfComponents", 1);
    if (comps == 0 || comps > 4096) file.fail_at(*a, std::string(kind) + " '" + d.name + "': bad NumberOfComponents");
    d.components = static_cast<int>(comps);
    uint64_t count = 0;
    if (!checked_mul(tuples, comps, count)) file.fail_at(*a, "array size overflows");
    d.values = decode_reals(file, *a, count, std::string(kind) + " '" + d.name + "'");
    out.push_back(std::move(d));
  }
  return out;
}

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

}  // namespace msk::io::meshio
