// STL reader, ASCII and binary; identical corners are merged into shared vertices.
#include <io/stl.hpp>

#include "mesh_build.hpp"
#include "mesh_bytes.hpp"
#include "mesh_text.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace msk::io {

namespace {

constexpr std::size_t header_size = 80;
constexpr std::size_t facet_size = 50;

// Merges corners with identical coordinates (-0 and +0 alike).
class Welder {
 public:
  explicit Welder(meshio::MeshBuilder& mesh) : mesh_(mesh) {}
  int32_t add(double x, double y, double z) {
    const std::array<double, 3> key{x + 0.0, y + 0.0, z + 0.0};
    const auto [it, inserted] = index_.try_emplace(key, static_cast<int32_t>(mesh_.vertex_count()));
    if (inserted) mesh_.add_vertex(key[0], key[1], key[2]);
    return it->second;
  }
  void reserve(std::size_t n) { index_.reserve(n); }

 private:
  struct Hash {
    std::size_t operator()(const std::array<double, 3>& k) const noexcept {
      uint64_t h = 0xcbf29ce484222325ULL;
      for (const double d : k) {
        uint64_t b = 0;
        std::memcpy(&b, &d, sizeof b);
        h = (h ^ b) * 0x100000001b3ULL;
        h ^= h >> 29;
      }
      return static_cast<std::size_t>(h);
    }
  };
  meshio::MeshBuilder& mesh_;
  std::unordered_map<std::array<double, 3>, int32_t, Hash> index_;
};

PolyData parse_binary(meshio::Bytes bytes, const std::string& name, double unit) {
  meshio::ByteCursor cur(bytes, name, /*big_endian=*/false, header_size);
  const uint32_t n = cur.read<uint32_t>("triangle count");
  const uint64_t needed = header_size + 4 + uint64_t{n} * facet_size;
  if (needed != bytes.size())
    cur.fail_at(header_size, "binary STL declares " + std::to_string(n) + " triangles (" + std::to_string(needed) +
                                 " bytes) but the file has " + std::to_string(bytes.size()) + " bytes");
  meshio::MeshBuilder mesh;
  Welder welder(mesh);
  welder.reserve(n);
  for (uint32_t t = 0; t < n; ++t) {
    cur.take(12, "facet normal");
    int32_t corner[3];
    for (int32_t& c : corner) {
      const std::size_t at = cur.pos();
      const auto x = static_cast<double>(cur.read<float>("vertex"));
      const auto y = static_cast<double>(cur.read<float>("vertex"));
      const auto z = static_cast<double>(cur.read<float>("vertex"));
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
        cur.fail_at(at, "triangle " + std::to_string(t) + " has a non-finite vertex coordinate");
      c = welder.add(x, y, z);
    }
    mesh.add_triangle(corner[0], corner[1], corner[2]);
    cur.take(2, "attribute byte count");
  }
  PolyData out;
  out.mesh = mesh.finish(unit);
  return out;
}

PolyData parse_ascii(std::string_view text, const std::string& name, double unit) {
  meshio::TextCursor cur(text, name);
  const auto expect_word = [&cur](std::string_view word) {
    const std::string_view tok = cur.expect("'" + std::string(word) + "'");
    if (!meshio::iequals(tok, word))
      cur.fail("expected '" + std::string(word) + "', got '" + std::string(tok.substr(0, 40)) + "'");
  };
  expect_word("solid");
  cur.end_line();
  meshio::MeshBuilder mesh;
  Welder welder(mesh);
  std::vector<int32_t> corners;
  for (;;) {
    const std::string_view tok = cur.expect("'facet' or 'endsolid'");
    if (meshio::iequals(tok, "endsolid")) {
      cur.end_line();
      if (cur.at_end()) break;
      expect_word("solid");  // another solid follows
      cur.end_line();
      continue;
    }
    if (!meshio::iequals(tok, "facet"))
      cur.fail("expected 'facet' or 'endsolid', got '" + std::string(tok.substr(0, 40)) + "'");
    expect_word("normal");
    for (int k = 0; k < 3; ++k) cur.next_real("facet normal component");
    expect_word("outer");
    expect_word("loop");
    corners.clear();
    for (;;) {
      const std::string_view v = cur.expect("'vertex' or 'endloop'");
      if (meshio::iequals(v, "endloop")) break;
      if (!meshio::iequals(v, "vertex"))
        cur.fail("expected 'vertex' or 'endloop', got '" + std::string(v.substr(0, 40)) + "'");
      const double x = cur.next_finite("vertex x");
      const double y = cur.next_finite("vertex y");
      const double z = cur.next_finite("vertex z");
      if (mesh.vertex_count() >= meshio::max_vertices) cur.fail("too many vertices");
      corners.push_back(welder.add(x, y, z));
    }
    mesh.add_polygon(std::span<const int32_t>(corners));
    expect_word("endfacet");
  }
  PolyData out;
  out.mesh = mesh.finish(unit);
  return out;
}

bool looks_ascii(std::string_view text) {
  const std::size_t start = text.find_first_not_of(" \t\r\n");
  if (start == std::string_view::npos || text.size() - start < 5 || !meshio::iequals(text.substr(start, 5), "solid"))
    return false;
  return text.substr(0, 512).find('\0') == std::string_view::npos;
}

}  // namespace

PolyData parse_stl(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "parse_stl");
  if (bytes.size() >= header_size + 4) {
    const uint64_t n = meshio::load<uint32_t>(bytes.data() + header_size, false);
    if (header_size + 4 + n * facet_size == bytes.size()) return parse_binary(bytes, name, options.length_unit_m);
  }
  const std::string_view text = meshio::as_chars(bytes);
  if (looks_ascii(text)) return parse_ascii(text, name, options.length_unit_m);
  if (bytes.size() >= header_size + 4)
    return parse_binary(bytes, name, options.length_unit_m);  // reports the size mismatch
  throw ParseError(name, Position::byte_offset, 0,
                   "neither ASCII STL (no leading 'solid') nor binary STL (" + std::to_string(bytes.size()) +
                       " bytes, less than the 84-byte header)");
}

PolyData read_stl(const std::filesystem::path& path, const MeshReadOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "read_stl");
  const meshio::FileBytes file(path);
  return parse_stl(file.bytes(), path.string(), options);
}

}  // namespace msk::io
