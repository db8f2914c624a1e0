// PLY reader: vertex x, y, z and face vertex_indices; other elements and properties are
// read past (every count checked against the bytes left) and dropped.
#include <io/ply.hpp>

#include "mesh_build.hpp"
#include "mesh_bytes.hpp"
#include "mesh_text.hpp"
#include "ply_header.hpp"

#include <cmath>
#include <type_traits>

namespace msk::io {

namespace {

using meshio::PlyElement;
using meshio::PlyType;

// Values from the ascii body, by token.
class AsciiSource {
 public:
  AsciiSource(std::string_view text, const std::string& file, uint64_t line) : cur_(text, file, line) {}
  double real(PlyType, const char* what) { return cur_.next_real(what); }
  int64_t integer(PlyType, const char* what) { return cur_.next_integer(what); }
  void skip(PlyType, const char* what) { cur_.expect(what); }
  /// Upper bound of the values left (each needs a character and a separator).
  uint64_t values_left() const { return (cur_.remaining() + 1) / 2; }
  std::size_t min_bytes(PlyType) const { return 2; }
  [[noreturn]] void fail(const std::string& reason) const { cur_.fail(reason); }

 private:
  meshio::TextCursor cur_;
};

// Values from a binary body, by byte.
class BinarySource {
 public:
  BinarySource(meshio::Bytes bytes, const std::string& file, bool big_endian, std::size_t start)
      : cur_(bytes, file, big_endian, start) {}
  double real(PlyType t, const char* what) {
    item_ = cur_.pos();
    if (t == PlyType::float32) return static_cast<double>(cur_.read<float>(what));
    if (t == PlyType::float64) return cur_.read<double>(what);
    return static_cast<double>(integer(t, what));
  }
  int64_t integer(PlyType t, const char* what) {
    item_ = cur_.pos();
    switch (t) {
      case PlyType::int8:
        return cur_.read<int8_t>(what);
      case PlyType::uint8:
        return cur_.read<uint8_t>(what);
      case PlyType::int16:
        return cur_.read<int16_t>(what);
      case PlyType::uint16:
        return cur_.read<uint16_t>(what);
      case PlyType::int32:
        return cur_.read<int32_t>(what);
      case PlyType::uint32:
        return cur_.read<uint32_t>(what);
      case PlyType::float32:
      case PlyType::float64:
        break;
    }
    fail("non-integer value where an integer is needed");
  }
  void skip(PlyType t, const char* what) { cur_.take(meshio::ply_size(t), what); }
  uint64_t values_left() const { return cur_.remaining(); }
  std::size_t min_bytes(PlyType t) const { return meshio::ply_size(t); }
  [[noreturn]] void fail(const std::string& reason) const { cur_.fail_at(item_, reason); }

 private:
  meshio::ByteCursor cur_;
  std::size_t item_ = 0;
};

template <class Source>
class BodyReader {
 public:
  BodyReader(Source& src, uint64_t nverts) : src_(src), nverts_(nverts) {}

  void element(const PlyElement& e) {
    if (e.properties.empty()) return;
    uint64_t min_item = 0;
    for (const auto& p : e.properties) min_item += src_.min_bytes(p.list ? p.count_type : p.type);
    if (min_item == 0) return;  // not reached: every property takes at least one byte
    const bool ascii = std::is_same_v<Source, AsciiSource>;
    const uint64_t left = ascii ? src_.values_left() * 2 : src_.values_left();
    if (e.count > left / min_item)
      src_.fail("element '" + e.name + "' declares " + std::to_string(e.count) +
                " items but the data left holds at most " + std::to_string(left / min_item));
    const bool vertex = e.name == "vertex";
    const bool face = e.name == "face";
    if (vertex) mesh_.reserve_vertices(static_cast<std::size_t>(e.count));
    for (uint64_t i = 0; i < e.count; ++i) {
      double xyz[3] = {0, 0, 0};
      for (const auto& p : e.properties) {
        if (p.list) {
          list(p, face && (p.name == "vertex_indices" || p.name == "vertex_index"));
        } else if (vertex && (p.name == "x" || p.name == "y" || p.name == "z")) {
          const double v = src_.real(p.type, "vertex coordinate");
          if (!std::isfinite(v)) src_.fail("vertex " + std::to_string(i) + " has a non-finite " + p.name);
          xyz[p.name[0] - 'x'] = v;
        } else {
          src_.skip(p.type, "property value");
        }
      }
      if (vertex) mesh_.add_vertex(xyz[0], xyz[1], xyz[2]);
    }
  }

  meshio::MeshBuilder& mesh() { return mesh_; }

 private:
  void list(const meshio::PlyProperty& p, bool indices) {
    const int64_t n = src_.integer(p.count_type, "list count");
    if (n < 0 || static_cast<uint64_t>(n) > src_.values_left() / src_.min_bytes(p.type))
      src_.fail("list count " + std::to_string(n) + " exceeds the data left");
    if (!indices) {
      for (int64_t k = 0; k < n; ++k) src_.skip(p.type, "list item");
      return;
    }
    polygon_.clear();
    for (int64_t k = 0; k < n; ++k) {
      const int64_t v = src_.integer(p.type, "vertex index");
      if (v < 0 || static_cast<uint64_t>(v) >= nverts_)
        src_.fail("face vertex index " + std::to_string(v) + " out of range (" + std::to_string(nverts_) +
                  " vertices)");
      polygon_.push_back(v);
    }
    mesh_.add_polygon(std::span<const int64_t>(polygon_));
  }

  Source& src_;
  uint64_t nverts_;
  meshio::MeshBuilder mesh_;
  std::vector<int64_t> polygon_;
};

// Checks the header for the properties the reader needs; returns the vertex count.
uint64_t check_header(const meshio::PlyHeader& h, const std::string& name) {
  uint64_t nverts = 0;
  for (const PlyElement& e : h.elements) {
    const auto fail = [&](const std::string& reason) { throw ParseError(name, Position::line, e.line, reason); };
    if (e.name == "vertex") {
      if (e.count > meshio::max_vertices) fail("too many vertices (" + std::to_string(e.count) + ")");
      nverts = e.count;
      for (const char* axis : {"x", "y", "z"}) {
        bool found = false;
        for (const auto& p : e.properties) found = found || (p.name == axis && !p.list);
        if (!found) fail(std::string("vertex element has no scalar property ") + axis);
      }
    } else if (e.name == "face") {
      bool found = false;
      for (const auto& p : e.properties)
        if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
          if (!meshio::ply_is_integer(p.type)) fail("face vertex indices must have an integer type");
          found = true;
        }
      if (!found) fail("face element has no vertex_indices list");
    }
  }
  return nverts;
}

}  // namespace

PolyData parse_ply(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "parse_ply");
  const std::string_view text = meshio::as_chars(bytes);
  const meshio::PlyHeader h = meshio::parse_ply_header(text, name);
  const uint64_t nverts = check_header(h, name);
  PolyData out;
  if (h.format == meshio::PlyHeader::Format::ascii) {
    AsciiSource src(text.substr(h.data_start), name, h.data_line);
    BodyReader<AsciiSource> body(src, nverts);
    for (const PlyElement& e : h.elements) body.element(e);
    out.mesh = body.mesh().finish(options.length_unit_m);
  } else {
    BinarySource src(bytes, name, h.format == meshio::PlyHeader::Format::binary_big_endian, h.data_start);
    BodyReader<BinarySource> body(src, nverts);
    for (const PlyElement& e : h.elements) body.element(e);
    out.mesh = body.mesh().finish(options.length_unit_m);
  }
  return out;
}

PolyData read_ply(const std::filesystem::path& path, const MeshReadOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "read_ply");
  const meshio::FileBytes file(path);
  return parse_ply(file.bytes(), path.string(), options);
}

}  // namespace msk::io
