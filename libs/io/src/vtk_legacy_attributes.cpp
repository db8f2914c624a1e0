// Legacy VTK dataset attributes: SCALARS, VECTORS, NORMALS, TEXTURE_COORDINATES, TENSORS,
// COLOR_SCALARS, GLOBAL_IDS, PEDIGREE_IDS, EDGE_FLAGS, LOOKUP_TABLE (skipped) and FIELD arrays.
#include "vtk_legacy_parser.hpp"

#include <limits>

namespace msk::io::vtk_detail {
namespace {

constexpr uint64_t kMaxComponents = 1u << 16;

Scalar read_type(Cursor& c, std::string_view what) {
  const std::string_view t = c.expect_token(what);
  const auto type = scalar_from_name(t);
  if (!type) c.fail(c.offset() - t.size(), "unsupported " + std::string(what) + " " + Cursor::quoted(t));
  return *type;
}

uint64_t checked_product(Cursor& c, uint64_t tuples, uint64_t components, std::string_view what) {
  if (components != 0 && tuples > std::numeric_limits<uint64_t>::max() / components)
    c.fail(std::string(what) + ": " + std::to_string(tuples) + " x " + std::to_string(components) +
           " values overflow");
  return tuples * components;
}

/// Reads `tuples` x `components` values of `type` (binary unsigned char colours scaled to [0, 1]).
DataArray read_array(Cursor& c, std::string name, Scalar type, uint64_t tuples, uint64_t components,
                     bool unit_colours = false) {
  if (components == 0 || components > kMaxComponents)
    c.fail("array " + Cursor::quoted(name) + ": " + std::to_string(components) + " components is out of range");
  const uint64_t count = checked_product(c, tuples, components, "array " + Cursor::quoted(name));
  c.require_room(count, type, "array " + Cursor::quoted(name));
  DataArray array{std::move(name), static_cast<int>(components), {}};
  array.values.resize(static_cast<size_t>(count));
  const double scale = unit_colours && c.binary() ? 1.0 / 255.0 : 1.0;
  for (double& v : array.values) {
    size_t at = 0;
    v = c.real(type, at) * scale;
  }
  return array;
}

/// The name token of an attribute, %XX-decoded.
std::string read_name(Cursor& c, std::string_view keyword) {
  return decode_name(c.expect_token("the " + std::string(keyword) + " name"));
}

/// SCALARS name type [components] then an optional LOOKUP_TABLE line.
DataArray read_scalars(Cursor& c, uint64_t tuples) {
  std::string name = read_name(c, "SCALARS");
  const Scalar type = read_type(c, "SCALARS data type");
  uint64_t components = 1;
  if (const auto t = c.token_on_line()) {
    const auto [end, ec] = std::from_chars(t->data(), t->data() + t->size(), components);
    if (ec != std::errc() || end != t->data() + t->size() || components == 0 || components > 4)
      c.fail(c.offset() - t->size(), "SCALARS " + Cursor::quoted(name) + ": expected 1 to 4 components, found " +
                                         Cursor::quoted(*t));
  }
  if (c.binary()) c.end_header_line();
  if (const auto t = c.peek_token(); t && iequals(*t, "LOOKUP_TABLE")) {
    (void)c.token();
    (void)c.expect_token("the lookup table name");
    if (c.binary()) c.end_header_line();
  }
  return read_array(c, std::move(name), type, tuples, components);
}

void skip_lookup_table(Cursor& c) {
  (void)c.expect_token("the LOOKUP_TABLE name");
  const uint64_t size = c.expect_count("the LOOKUP_TABLE size");
  if (c.binary()) c.end_header_line();
  const Scalar type = c.binary() ? Scalar::u8 : Scalar::f32;
  const uint64_t count = checked_product(c, size, 4, "LOOKUP_TABLE");
  c.require_room(count, type, "LOOKUP_TABLE");
  for (uint64_t i = 0; i < count; ++i) {
    size_t at = 0;
    (void)c.real(type, at);
  }
}

/// name type, then `components` values per tuple.
DataArray read_typed(Cursor& c, std::string_view keyword, uint64_t tuples, uint64_t components) {
  std::string name = read_name(c, keyword);
  const Scalar type = read_type(c, std::string(keyword) + " data type");
  if (c.binary()) c.end_header_line();
  return read_array(c, std::move(name), type, tuples, components);
}

}  // namespace

std::string decode_name(std::string_view name) {
  std::string out;
  const auto hex = [](char ch) {
    return ch >= '0' && ch <= '9' ? ch - '0' : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10 : ch >= 'A' && ch <= 'F' ? ch - 'A' + 10 : -1;
  };
  for (size_t i = 0; i < name.size(); ++i) {
    if (name[i] == '%' && i + 2 < name.size() && hex(name[i + 1]) >= 0 && hex(name[i + 2]) >= 0) {
      out += static_cast<char>(hex(name[i + 1]) * 16 + hex(name[i + 2]));
      i += 2;
    } else {
      out += name[i];
    }
  }
  return out;
}

void skip_metadata(Cursor& c) {
  (void)c.line();  // the rest of the METADATA line
  while (const auto l = c.line())
    if (l->find_first_not_of(" \t\r") == std::string_view::npos) return;
}

std::vector<DataArray> read_field(Parser& p, uint64_t tuples, bool check_tuples) {
  Cursor& c = p.cursor;
  const uint64_t n = c.expect_count("the number of FIELD arrays");
  // Each array takes at least a header of four tokens.
  if (n > c.remaining() / 8 + 1) c.fail("FIELD: " + std::to_string(n) + " arrays cannot fit in the bytes left");
  std::vector<DataArray> arrays;
  for (uint64_t i = 0; i < n; ++i) {
    const std::string_view raw_name = c.expect_token("a FIELD array name");
    const size_t at = c.offset() - raw_name.size();
    if (raw_name == "NULL_ARRAY") continue;
    std::string name = decode_name(raw_name);
    const uint64_t components = c.expect_count("the FIELD array's component count");
    const uint64_t count = c.expect_count("the FIELD array's tuple count");
    const Scalar type = read_type(c, "FIELD array data type");
    if (check_tuples && count != tuples)
      c.fail(at, "FIELD array " + Cursor::quoted(name) + " has " + std::to_string(count) + " tuples, expected " +
                     std::to_string(tuples));
    if (c.binary()) c.end_header_line();
    arrays.push_back(read_array(c, std::move(name), type, count, components));
    if (const auto t = c.peek_token(); t && iequals(*t, "METADATA")) {
      (void)c.token();
      skip_metadata(c);
    }
  }
  return arrays;
}

bool read_attribute(Parser& p, std::string_view keyword, size_t at) {
  Cursor& c = p.cursor;
  const bool point = p.attributes == Parser::Attributes::point;
  const uint64_t tuples = point ? static_cast<uint64_t>(p.point_count) : p.total_cells();
  std::vector<DataArray>& target = point ? p.point_data : p.cell_data;
  const auto is = [&](std::string_view k) { return iequals(keyword, k); };
  if (is("SCALARS")) {
    target.push_back(read_scalars(c, tuples));
  } else if (is("VECTORS") || is("NORMALS")) {
    target.push_back(read_typed(c, keyword, tuples, 3));
  } else if (is("TENSORS")) {
    target.push_back(read_typed(c, keyword, tuples, 9));
  } else if (is("TENSORS6")) {
    target.push_back(read_typed(c, keyword, tuples, 6));
  } else if (is("GLOBAL_IDS") || is("PEDIGREE_IDS") || is("EDGE_FLAGS")) {
    target.push_back(read_typed(c, keyword, tuples, 1));
  } else if (is("TEXTURE_COORDINATES")) {
    std::string name = read_name(c, keyword);
    const uint64_t dimension = c.expect_count("the texture coordinate dimension");
    if (dimension < 1 || dimension > 3) c.fail(at, "TEXTURE_COORDINATES dimension must be 1 to 3");
    const Scalar type = read_type(c, "TEXTURE_COORDINATES data type");
    if (c.binary()) c.end_header_line();
    target.push_back(read_array(c, std::move(name), type, tuples, dimension));
  } else if (is("COLOR_SCALARS")) {
    std::string name = read_name(c, keyword);
    const uint64_t components = c.expect_count("the COLOR_SCALARS component count");
    if (c.binary()) c.end_header_line();
    target.push_back(read_array(c, std::move(name), c.binary() ? Scalar::u8 : Scalar::f32, tuples, components, true));
  } else if (is("LOOKUP_TABLE")) {
    skip_lookup_table(c);
  } else if (is("FIELD")) {
    (void)c.expect_token("the FIELD name");
    for (DataArray& a : read_field(p, tuples, true)) target.push_back(std::move(a));
  } else {
    return false;
  }
  return true;
}

}  // namespace msk::io::vtk_detail
