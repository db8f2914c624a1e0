// Wavefront OBJ reader: vertices and faces; everything else is skipped.
#include <io/obj.hpp>

#include "mesh_build.hpp"
#include "mesh_bytes.hpp"
#include "mesh_text.hpp"

#include <vector>

namespace msk::io {

namespace {

// Resolves a 1-based or negative (relative) OBJ index against the `count` defined so far.
// Returns the 0-based index, or -1 when it is 0 or out of range.
int64_t resolve(int64_t index, uint64_t count) {
  const auto n = static_cast<int64_t>(count);
  if (index > 0 && index <= n) return index - 1;
  if (index < 0 && index >= -n) return n + index;
  return -1;
}

class ObjReader {
 public:
  ObjReader(std::string_view text, const std::string& name) : cur_(text, name, 1, '#') {}

  PolyData read(double unit) {
    for (;;) {
      const std::string_view key = cur_.token();
      if (key.empty()) break;
      if (key == "v") {
        vertex();
      } else if (key == "vt") {
        ++texcoords_;
      } else if (key == "vn") {
        ++normals_;
      } else if (key == "f" || key == "fo") {
        face();
      }
      // Anything else (vp, l, p, o, g, s, usemtl, mtllib, free-form) is skipped.
      cur_.end_line();
    }
    PolyData out;
    out.mesh = mesh_.finish(unit);
    return out;
  }

 private:
  void vertex() {
    const double x = coordinate("x");
    const double y = coordinate("y");
    const double z = coordinate("z");
    if (mesh_.vertex_count() >= meshio::max_vertices) cur_.fail("too many vertices");
    mesh_.add_vertex(x, y, z);
  }

  double coordinate(const char* axis) {
    const std::string_view tok = cur_.token_on_line();
    if (tok.empty()) cur_.fail(std::string("vertex needs x, y and z; ") + axis + " is missing");
    return cur_.to_finite(tok, std::string("vertex ") + axis);
  }

  // One corner "v", "v/vt", "v//vn" or "v/vt/vn": returns the 0-based vertex index.
  int64_t corner(std::string_view tok) {
    std::string_view parts[3];
    int n = 0;
    std::size_t start = 0;
    for (std::size_t i = 0; i <= tok.size(); ++i) {
      if (i == tok.size() || tok[i] == '/') {
        if (n == 3) cur_.fail("face corner '" + std::string(tok.substr(0, 40)) + "' has more than three parts");
        parts[n++] = tok.substr(start, i - start);
        start = i + 1;
      }
    }
    const int64_t v = resolve(cur_.to_integer(parts[0], "face vertex index"), mesh_.vertex_count());
    if (v < 0)
      cur_.fail("face vertex index " + std::string(parts[0]) + " out of range (" +
                std::to_string(mesh_.vertex_count()) + " vertices defined so far)");
    if (n >= 2 && !parts[1].empty() && resolve(cur_.to_integer(parts[1], "face texture index"), texcoords_) < 0)
      cur_.fail("face texture index " + std::string(parts[1]) + " out of range (" + std::to_string(texcoords_) +
                " defined so far)");
    if (n == 3 && resolve(cur_.to_integer(parts[2], "face normal index"), normals_) < 0)
      cur_.fail("face normal index " + std::string(parts[2]) + " out of range (" + std::to_string(normals_) +
                " defined so far)");
    return v;
  }

  void face() {
    polygon_.clear();
    for (std::string_view tok = cur_.token_on_line(); !tok.empty(); tok = cur_.token_on_line())
      polygon_.push_back(corner(tok));
    mesh_.add_polygon(std::span<const int64_t>(polygon_));
  }

  meshio::TextCursor cur_;
  meshio::MeshBuilder mesh_;
  std::vector<int64_t> polygon_;
  uint64_t texcoords_ = 0;
  uint64_t normals_ = 0;
};

}  // namespace

PolyData parse_obj(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "parse_obj");
  return ObjReader(meshio::as_chars(bytes), name).read(options.length_unit_m);
}

PolyData read_obj(const std::filesystem::path& path, const MeshReadOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "read_obj");
  const meshio::FileBytes file(path);
  return parse_obj(file.bytes(), path.string(), options);
}

}  // namespace msk::io
