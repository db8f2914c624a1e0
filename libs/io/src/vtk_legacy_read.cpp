// Legacy VTK PolyData reader: header, POINTS, the four cell sections and assembly. The
// dataset attributes are in vtk_legacy_attributes.cpp.
#include <io/vtk_legacy.hpp>

#include "vtk_legacy_parser.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace msk::io {
namespace vtk_detail {
namespace {

constexpr std::array<std::string_view, 4> kSectionNames{"VERTICES", "LINES", "POLYGONS", "TRIANGLE_STRIPS"};

void read_header(Parser& p) {
  Cursor& c = p.cursor;
  constexpr std::string_view magic = "# vtk DataFile Version";
  const auto first = c.line();
  if (!first || first->substr(0, magic.size()) != magic)
    c.fail(0, "not a legacy VTK file: the first line must start with \"# vtk DataFile Version\"");
  std::string_view version = first->substr(magic.size());
  while (!version.empty() && version.front() == ' ') version.remove_prefix(1);
  for (char ch : version) {
    if (ch < '0' || ch > '9') break;
    p.version_major = p.version_major * 10 + (ch - '0');
    if (p.version_major > 1000) break;
  }
  if (!c.line()) c.fail("truncated: the title line is missing");
  const size_t format_at = c.offset();
  const std::string_view format = c.expect_token("ASCII or BINARY");
  if (iequals(format, "BINARY")) {
    c.set_binary(true);
  } else if (!iequals(format, "ASCII")) {
    c.fail(format_at, "expected ASCII or BINARY, found " + Cursor::quoted(format));
  }
  const std::string_view dataset = c.expect_token("DATASET");
  if (!iequals(dataset, "DATASET")) c.fail(c.offset() - dataset.size(), "expected DATASET, found " + Cursor::quoted(dataset));
  const std::string_view type = c.expect_token("the dataset type");
  if (!iequals(type, "POLYDATA"))
    c.fail(c.offset() - type.size(), "unsupported dataset type " + Cursor::quoted(type) + " (only POLYDATA is read)");
}

Scalar read_type(Cursor& c, std::string_view what) {
  const std::string_view t = c.expect_token(what);
  const auto type = scalar_from_name(t);
  if (!type) c.fail(c.offset() - t.size(), "unsupported " + std::string(what) + " " + Cursor::quoted(t));
  return *type;
}

void read_points(Parser& p, size_t at) {
  Cursor& c = p.cursor;
  if (p.have_points) c.fail(at, "a second POINTS section");
  if (p.attributes != Parser::Attributes::none) c.fail(at, "POINTS after POINT_DATA or CELL_DATA");
  const uint64_t n = c.expect_count("the number of points");
  const Scalar type = read_type(c, "POINTS data type");
  if (n > static_cast<uint64_t>(std::numeric_limits<int32_t>::max()))
    c.fail(at, "POINTS: " + std::to_string(n) + " points is more than 32-bit indices can address");
  if (c.binary()) c.end_header_line();
  c.require_room(3 * n, type, "POINTS");
  p.points.resize(static_cast<Eigen::Index>(n), 3);
  const double unit = p.options.length_unit_m;
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(n); ++i)
    for (int k = 0; k < 3; ++k) {
      size_t value_at = 0;
      const double raw = c.real(type, value_at);
      const double v = raw * unit;
      if (!std::isfinite(v))
        c.fail(value_at, "point " + std::to_string(i) + " coordinate " + std::to_string(k) + " is " +
                             (std::isnan(raw) ? "NaN" : std::isinf(raw) ? "infinite" : "out of range after scaling"));
      p.points(i, k) = v;
    }
  p.point_count = static_cast<int64_t>(n);
  p.have_points = true;
}

/// Turns one cell of `section` into triangles (polygon fan or strip; nothing for the others).
void emit(Parser& p, CellSection section, uint32_t cell, const int32_t* ids, size_t k) {
  if (k < 3 || (section != CellSection::polygons && section != CellSection::strips)) return;
  for (size_t j = 0; j + 2 < k; ++j) {
    if (section == CellSection::polygons)
      p.triangles.push_back({ids[0], ids[j + 1], ids[j + 2]});
    else if (j % 2 == 0)
      p.triangles.push_back({ids[j], ids[j + 1], ids[j + 2]});
    else
      p.triangles.push_back({ids[j + 1], ids[j], ids[j + 2]});
    p.triangle_cell.push_back(cell);
    p.triangle_section.push_back(section);
  }
}

int32_t read_index(Parser& p, Scalar type, std::string_view section, uint64_t cell) {
  size_t at = 0;
  const int64_t id = p.cursor.integer(type, at);
  if (id < 0 || id >= p.point_count)
    p.cursor.fail(at, std::string(section) + " cell " + std::to_string(cell) + " refers to point " +
                          std::to_string(id) + " of " + std::to_string(p.point_count));
  return static_cast<int32_t>(id);
}

/// The classic layout: `size` integers, each cell its point count followed by its points.
void read_counted_cells(Parser& p, CellSection section, uint64_t n, uint64_t size) {
  Cursor& c = p.cursor;
  const std::string_view name = kSectionNames[static_cast<size_t>(section)];
  if (n > size) c.fail(std::string(name) + ": " + std::to_string(n) + " cells cannot fit in " + std::to_string(size) + " values");
  if (c.binary()) c.end_header_line();
  c.require_room(size, Scalar::i32, name);
  std::vector<int32_t> ids;
  uint64_t used = 0;
  for (uint64_t cell = 0; cell < n; ++cell) {
    size_t at = 0;
    if (used >= size)
      c.fail(std::string(name) + ": cell " + std::to_string(cell) + " of " + std::to_string(n) +
             " starts past the announced list size " + std::to_string(size));
    const int64_t k = c.integer(Scalar::i32, at);
    if (k < 0 || static_cast<uint64_t>(k) >= size - used)
      c.fail(at, std::string(name) + " cell " + std::to_string(cell) + " has " + std::to_string(k) +
                     " points; the announced list size " + std::to_string(size) + " leaves room for " +
                     std::to_string(size - used - 1));
    used += 1 + static_cast<uint64_t>(k);
    ids.resize(static_cast<size_t>(k));
    for (auto& id : ids) id = read_index(p, Scalar::i32, name, cell);
    emit(p, section, static_cast<uint32_t>(cell), ids.data(), ids.size());
  }
  if (used != size)
    c.fail(std::string(name) + ": the list size is " + std::to_string(size) + " but the " + std::to_string(n) +
           " cells use " + std::to_string(used));
}

Scalar read_block_header(Parser& p, std::string_view keyword, std::string_view section) {
  Cursor& c = p.cursor;
  const std::string_view t = c.expect_token(keyword);
  if (!iequals(t, keyword))
    c.fail(c.offset() - t.size(), std::string(section) + ": expected " + std::string(keyword) + ", found " + Cursor::quoted(t));
  const Scalar type = read_type(c, std::string(keyword) + " type");
  if (type == Scalar::f32 || type == Scalar::f64) c.fail(std::string(keyword) + " must have an integer type");
  if (c.binary()) c.end_header_line();
  return type;
}

/// The 5.x layout: `n` offsets (cells + 1) and `size` connectivity entries.
void read_offset_cells(Parser& p, CellSection section, uint64_t n, uint64_t size) {
  Cursor& c = p.cursor;
  const std::string_view name = kSectionNames[static_cast<size_t>(section)];
  const Scalar offset_type = read_block_header(p, "OFFSETS", name);
  c.require_room(n, offset_type, "OFFSETS");
  std::vector<uint64_t> offsets(static_cast<size_t>(n));
  for (uint64_t i = 0; i < n; ++i) {
    size_t at = 0;
    const int64_t o = c.integer(offset_type, at);
    const uint64_t previous = i == 0 ? 0 : offsets[i - 1];
    if (o < 0 || static_cast<uint64_t>(o) < previous || static_cast<uint64_t>(o) > size || (i == 0 && o != 0))
      c.fail(at, std::string(name) + ": offset " + std::to_string(i) + " = " + std::to_string(o) +
                     " is not in order within [0, " + std::to_string(size) + "] starting at 0");
    offsets[i] = static_cast<uint64_t>(o);
  }
  if ((n == 0 && size != 0) || (n > 0 && offsets.back() != size))
    c.fail(std::string(name) + ": the offsets end at " + std::to_string(n ? offsets.back() : 0) +
           " but the connectivity has " + std::to_string(size) + " entries");
  const Scalar id_type = read_block_header(p, "CONNECTIVITY", name);
  c.require_room(size, id_type, "CONNECTIVITY");
  std::vector<int32_t> ids(static_cast<size_t>(size));
  for (uint64_t cell = 0; cell + 1 < n; ++cell)
    for (uint64_t j = offsets[cell]; j < offsets[cell + 1]; ++j) ids[j] = read_index(p, id_type, name, cell);
  for (uint64_t cell = 0; cell + 1 < n; ++cell)
    emit(p, section, static_cast<uint32_t>(cell), ids.data() + offsets[cell], offsets[cell + 1] - offsets[cell]);
}

void read_cells(Parser& p, CellSection section, size_t at) {
  Cursor& c = p.cursor;
  const auto s = static_cast<size_t>(section);
  const std::string name(kSectionNames[s]);
  if (!p.have_points) c.fail(at, name + " before POINTS");
  if (p.have_section[s]) c.fail(at, "a second " + name + " section");
  if (p.attributes != Parser::Attributes::none) c.fail(at, name + " after POINT_DATA or CELL_DATA");
  const uint64_t n = c.expect_count("the number of " + name + " cells");
  const uint64_t size = c.expect_count("the size of the " + name + " list");
  if (p.version_major >= 5) {
    read_offset_cells(p, section, n, size);
    p.cell_counts[s] = n == 0 ? 0 : n - 1;
  } else {
    read_counted_cells(p, section, n, size);
    p.cell_counts[s] = n;
  }
  p.have_section[s] = true;
}

void read_body(Parser& p) {
  Cursor& c = p.cursor;
  while (const auto t = c.token()) {
    const size_t at = c.offset() - t->size();
    if (iequals(*t, "POINTS")) {
      read_points(p, at);
      continue;
    }
    bool cells = false;
    for (size_t s = 0; s < kSectionNames.size() && !cells; ++s)
      if (iequals(*t, kSectionNames[s])) {
        read_cells(p, static_cast<CellSection>(s), at);
        cells = true;
      }
    if (cells) continue;
    if (iequals(*t, "POINT_DATA") || iequals(*t, "CELL_DATA")) {
      const bool point = iequals(*t, "POINT_DATA");
      const uint64_t n = c.expect_count(point ? "the POINT_DATA count" : "the CELL_DATA count");
      const uint64_t expected = point ? static_cast<uint64_t>(p.point_count) : p.total_cells();
      if (n != expected)
        c.fail(at, std::string(*t) + " " + std::to_string(n) + " does not match the " + std::to_string(expected) +
                       (point ? " points" : " cells"));
      bool& seen = point ? p.seen_point_data : p.seen_cell_data;
      if (seen) c.fail(at, "a second " + std::string(*t) + " section");
      seen = true;
      p.attributes = point ? Parser::Attributes::point : Parser::Attributes::cell;
    } else if (iequals(*t, "METADATA")) {
      skip_metadata(c);
    } else if (iequals(*t, "FIELD") && p.attributes == Parser::Attributes::none) {
      (void)c.expect_token("the field name");
      (void)read_field(p, 0, false);  // dataset-level field data: not per point or cell
    } else if (p.attributes == Parser::Attributes::none || !read_attribute(p, *t, at)) {
      c.fail(at, "unknown or misplaced keyword " + Cursor::quoted(*t));
    }
  }
}

PolyData finish(Parser& p) {
  PolyData out;
  out.mesh.vertices = std::move(p.points);
  out.mesh.triangles.resize(static_cast<Eigen::Index>(p.triangles.size()), 3);
  for (size_t i = 0; i < p.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) out.mesh.triangles(static_cast<Eigen::Index>(i), k) = p.triangles[i][static_cast<size_t>(k)];
  out.point_data = std::move(p.point_data);
  std::array<uint64_t, 4> first_cell{};
  for (size_t s = 1; s < 4; ++s) first_cell[s] = first_cell[s - 1] + p.cell_counts[s - 1];
  for (const DataArray& per_cell : p.cell_data) {
    DataArray per_triangle{per_cell.name, per_cell.components, {}};
    const auto comps = static_cast<size_t>(per_cell.components);
    per_triangle.values.reserve(p.triangles.size() * comps);
    for (size_t t = 0; t < p.triangles.size(); ++t) {
      const size_t cell = first_cell[static_cast<size_t>(p.triangle_section[t])] + p.triangle_cell[t];
      const auto begin = per_cell.values.begin() + static_cast<std::ptrdiff_t>(cell * comps);
      per_triangle.values.insert(per_triangle.values.end(), begin, begin + static_cast<std::ptrdiff_t>(comps));
    }
    out.cell_data.push_back(std::move(per_triangle));
  }
  return out;
}

}  // namespace
}  // namespace vtk_detail

PolyData parse_vtk_legacy(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options) {
  if (!std::isfinite(options.length_unit_m) || !(options.length_unit_m > 0))
    throw std::invalid_argument(name + ": length_unit_m must be positive and finite, got " +
                                std::to_string(options.length_unit_m));
  vtk_detail::Parser parser(bytes, name, options);
  vtk_detail::read_header(parser);
  vtk_detail::read_body(parser);
  return vtk_detail::finish(parser);
}

PolyData read_vtk_legacy(const std::filesystem::path& path, const MeshReadOptions& options) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) throw IoError(path.string() + ": cannot determine the file size");
  std::vector<char> bytes(static_cast<size_t>(size));
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw IoError(path.string() + ": read error");
  return parse_vtk_legacy(std::as_bytes(std::span(bytes)), path.string(), options);
}

}  // namespace msk::io
