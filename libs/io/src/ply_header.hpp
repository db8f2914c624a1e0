#pragma once
// The header of a PLY file: format, elements and their properties.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io::meshio {

enum class PlyType : uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

std::size_t ply_size(PlyType t);
bool ply_is_integer(PlyType t);

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  // the item type of a list
  bool list = false;
  PlyType count_type = PlyType::uint8;
};

struct PlyElement {
  std::string name;
  uint64_t count = 0;
  std::vector<PlyProperty> properties;
  uint64_t line = 0;  // header line declaring it
};

struct PlyHeader {
  enum class Format : uint8_t { ascii, binary_little_endian, binary_big_endian };
  Format format = Format::ascii;
  std::vector<PlyElement> elements;
  std::size_t data_start = 0;  // byte offset of the first data byte
  uint64_t data_line = 1;      // line the data starts on (ascii)
};

/// Parses the header at the start of `text`. Throws ParseError (line, or byte 0 for a
/// missing "ply" magic) naming `file`.
PlyHeader parse_ply_header(std::string_view text, const std::string& file);

}  // namespace msk::io::meshio
