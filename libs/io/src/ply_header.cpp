#include "ply_header.hpp"

#include "mesh_text.hpp"

#include <io/error.hpp>

#include <optional>

namespace msk::io::meshio {

namespace {

struct NamedType {
  std::string_view name;
  PlyType type;
};
constexpr NamedType names[] = {
    {"char", PlyType::int8},       {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
    {"uint8", PlyType::uint8},     {"short", PlyType::int16},     {"int16", PlyType::int16},
    {"ushort", PlyType::uint16},   {"uint16", PlyType::uint16},   {"int", PlyType::int32},
    {"int32", PlyType::int32},     {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
    {"float", PlyType::float32},   {"float32", PlyType::float32}, {"double", PlyType::float64},
    {"float64", PlyType::float64},
};

PlyType type_of(TextCursor& cur, std::string_view tok) {
  for (const auto& n : names)
    if (n.name == tok) return n.type;
  cur.fail("unknown PLY property type '" + std::string(tok.substr(0, 40)) + "'");
}

std::string_view arg(TextCursor& cur, const char* what) {
  const std::string_view tok = cur.token_on_line();
  if (tok.empty()) cur.fail(std::string("header line lacks ") + what);
  return tok;
}

}  // namespace

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::int8:
    case PlyType::uint8:
      return 1;
    case PlyType::int16:
    case PlyType::uint16:
      return 2;
    case PlyType::int32:
    case PlyType::uint32:
    case PlyType::float32:
      return 4;
    case PlyType::float64:
      return 8;
  }
  return 8;
}

bool ply_is_integer(PlyType t) { return t != PlyType::float32 && t != PlyType::float64; }

PlyHeader parse_ply_header(std::string_view text, const std::string& file) {
  if (text.substr(0, 4) != "ply\n" && text.substr(0, 5) != "ply\r\n")
    throw ParseError(file, Position::byte_offset, 0, "not a PLY file (no 'ply' magic line)");
  TextCursor cur(text, file);
  cur.token();
  cur.end_line();
  PlyHeader h;
  bool have_format = false;
  for (;;) {
    const std::string_view kw = cur.token();
    if (kw.empty()) cur.fail("unexpected end of file in the header (no end_header)");
    if (kw == "end_header") {
      if (!have_format) cur.fail("header has no format line");
      cur.end_line();
      h.data_start = cur.pos();
      h.data_line = cur.line();
      return h;
    }
    if (kw == "comment" || kw == "obj_info") {
      cur.end_line();
      continue;
    }
    if (kw == "format") {
      const std::string_view f = arg(cur, "the format");
      if (f == "ascii")
        h.format = PlyHeader::Format::ascii;
      else if (f == "binary_little_endian")
        h.format = PlyHeader::Format::binary_little_endian;
      else if (f == "binary_big_endian")
        h.format = PlyHeader::Format::binary_big_endian;
      else
        cur.fail("unknown PLY format '" + std::string(f.substr(0, 40)) + "'");
      arg(cur, "the format version");
      have_format = true;
    } else if (kw == "element") {
      PlyElement e;
      e.name = arg(cur, "the element name");
      const std::string_view n = arg(cur, "the element count");
      const int64_t count = cur.to_integer(n, "element count");
      if (count < 0) cur.fail("negative element count");
      e.count = static_cast<uint64_t>(count);
      e.line = cur.token_line();
      h.elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (h.elements.empty()) cur.fail("property before any element");
      PlyProperty p;
      const std::string_view t = arg(cur, "the property type");
      if (t == "list") {
        p.list = true;
        p.count_type = type_of(cur, arg(cur, "the list count type"));
        if (!ply_is_integer(p.count_type)) cur.fail("list count type must be an integer type");
        p.type = type_of(cur, arg(cur, "the list item type"));
      } else {
        p.type = type_of(cur, t);
      }
      p.name = arg(cur, "the property name");
      h.elements.back().properties.push_back(std::move(p));
    } else {
      cur.fail("unknown PLY header keyword '" + std::string(kw.substr(0, 40)) + "'");
    }
    if (!cur.token_on_line().empty()) cur.fail("unexpected text at the end of the header line");
    cur.end_line();
  }
}

}  // namespace msk::io::meshio
