#include "vtp_cells.hpp"

namespace msk::io::meshio {

namespace {

using tinyxml2::XMLElement;

const XMLElement* named_array(const XMLElement& section, std::string_view name) {
  for (const XMLElement* a = section.FirstChildElement("DataArray"); a != nullptr;
       a = a->NextSiblingElement("DataArray")) {
    const char* n = a->Attribute("Name");
    if (n != nullptr && name == n) return a;
  }
  return nullptr;
}

// Decodes the connectivity into dst, failing for an index outside [0, npoints).
void indices(const VtpFile& file, const Cells& cells, int32_t* dst, uint64_t npoints) {
  int64_t bad = 0;
  const uint64_t at = cells.connectivity.to_indices(dst, static_cast<int64_t>(npoints), bad);
  if (at != cells.connectivity.size())
    file.fail_at(*cells.connectivity_el, cells.label + ": entry " + std::to_string(at) + " refers to point " +
                                             std::to_string(bad) + " of " + std::to_string(npoints));
}

}  // namespace

uint64_t Cells::triangles() const {
  uint64_t n = 0;
  int64_t prev = 0;
  for (const int64_t o : offsets) {
    n += o - prev >= 3 ? static_cast<uint64_t>(o - prev - 2) : 0;
    prev = o;
  }
  return n;
}

bool Cells::all_triangles() const {
  for (std::size_t i = 0; i < offsets.size(); ++i)
    if (offsets[i] != static_cast<int64_t>(3 * (i + 1))) return false;
  return true;
}

Cells read_cells(const VtpFile& file, const XMLElement& piece, const char* section, uint64_t count) {
  Cells cells;
  cells.label = std::string(section) + " connectivity";
  const XMLElement* el = piece.FirstChildElement(section);
  if (count == 0) return cells;
  const std::string s(section);
  if (el == nullptr)
    file.fail_at(piece, "Piece declares " + std::to_string(count) + " " + s + " but has no <" + s + ">");
  const XMLElement* conn = named_array(*el, "connectivity");
  const XMLElement* offs = named_array(*el, "offsets");
  if (conn == nullptr || offs == nullptr) file.fail_at(*el, s + " needs DataArrays named connectivity and offsets");
  cells.offsets = meshio::decode_integers(file, *offs, count, s + " offsets");
  int64_t prev = 0;
  for (std::size_t i = 0; i < cells.offsets.size(); ++i) {
    if (cells.offsets[i] < prev)
      file.fail_at(*offs, s + " offsets: entry " + std::to_string(i) + " (" + std::to_string(cells.offsets[i]) +
                              ") is less than the one before (" + std::to_string(prev) + ")");
    prev = cells.offsets[i];
  }
  cells.connectivity = meshio::open_array(file, *conn, static_cast<uint64_t>(prev), cells.label, true);
  cells.connectivity_el = conn;
  return cells;
}

void triangulate(const VtpFile& file, const Cells& polys, const Cells& strips, uint64_t npoints, uint64_t first_cell,
                 geometry::TriangleMatrix& tris, std::vector<uint64_t>* source) {
  Eigen::Index row = 0;
  if (polys.all_triangles()) {
    indices(file, polys, tris.data(), npoints);
    row = static_cast<Eigen::Index>(polys.offsets.size());
    if (source != nullptr)
      for (std::size_t c = 0; c < polys.offsets.size(); ++c) source->push_back(first_cell + c);
  } else {
    std::vector<int32_t> conn(polys.connectivity.size());
    indices(file, polys, conn.data(), npoints);
    int64_t start = 0;
    for (std::size_t c = 0; c < polys.offsets.size(); ++c) {
      for (int64_t k = start + 1; k + 1 < polys.offsets[c]; ++k, ++row) {
        tris.row(row) << conn[start], conn[k], conn[k + 1];
        if (source != nullptr) source->push_back(first_cell + c);
      }
      start = polys.offsets[c];
    }
  }
  // Strip triangles alternate orientation: (k, k+1, k+2) for even k, (k+1, k, k+2) for odd k.
  std::vector<int32_t> conn(strips.connectivity.size());
  if (!conn.empty()) indices(file, strips, conn.data(), npoints);
  int64_t start = 0;
  for (std::size_t c = 0; c < strips.offsets.size(); ++c) {
    for (int64_t k = start; k + 2 < strips.offsets[c]; ++k, ++row) {
      if ((k - start) % 2 == 0)
        tris.row(row) << conn[k], conn[k + 1], conn[k + 2];
      else
        tris.row(row) << conn[k + 1], conn[k], conn[k + 2];
      if (source != nullptr) source->push_back(first_cell + polys.offsets.size() + c);
    }
    start = strips.offsets[c];
  }
}

}  // namespace msk::io::meshio
