// OFF reader (ASCII): line-oriented, so that per-vertex and per-face extras are ignored.
#include <io/off.hpp>

#include "mesh_build.hpp"
#include "mesh_bytes.hpp"
#include "mesh_text.hpp"

#include <vector>

namespace msk::io {

namespace {

// The keyword's prefix letters ([ST][C][N][4][n]OFF); fails for binary, 4D and nD files.
void check_keyword(meshio::TextCursor& cur, std::string_view kw) {
  if (kw.size() < 3 || kw.substr(kw.size() - 3) != "OFF") cur.fail("not an OFF file (no OFF keyword)");
  std::string_view prefix = kw.substr(0, kw.size() - 3);
  if (prefix.substr(0, 2) == "ST") prefix.remove_prefix(2);
  if (!prefix.empty() && prefix[0] == 'C') prefix.remove_prefix(1);
  if (!prefix.empty() && prefix[0] == 'N') prefix.remove_prefix(1);
  if (!prefix.empty() && (prefix[0] == '4' || prefix[0] == 'n')) cur.fail("4D and nD OFF files are not supported");
  if (!prefix.empty()) cur.fail("unknown OFF keyword '" + std::string(kw.substr(0, 40)) + "'");
}

// The next line holding something (comments and blank lines skipped): its first token.
std::string_view first_token(meshio::TextCursor& cur, const std::string& what) {
  const std::string_view tok = cur.expect(what);
  return tok;
}

int64_t count_on_line(meshio::TextCursor& cur, const char* what) {
  const std::string_view tok = cur.token_on_line();
  if (tok.empty()) cur.fail(std::string("header lacks the ") + what);
  const int64_t n = cur.to_integer(tok, what);
  if (n < 0) cur.fail(std::string("negative ") + what);
  return n;
}

}  // namespace

PolyData parse_off(std::span<const std::byte> bytes, const std::string& name, const MeshReadOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "parse_off");
  meshio::TextCursor cur(meshio::as_chars(bytes), name, 1, '#');
  check_keyword(cur, first_token(cur, "the OFF keyword"));
  std::string_view tok = cur.token_on_line();
  if (tok == "BINARY") cur.fail("binary OFF is not supported");
  int64_t nv = 0;
  if (tok.empty()) {  // counts on the next line
    tok = first_token(cur, "the vertex count");
  }
  nv = cur.to_integer(tok, "vertex count");
  if (nv < 0) cur.fail("negative vertex count");
  const int64_t nf = count_on_line(cur, "face count");
  if (const std::string_view ne = cur.token_on_line(); !ne.empty()) cur.to_integer(ne, "edge count");
  cur.end_line();
  // Each vertex line holds at least "0 0 0\n" and each face line "0\n".
  uint64_t need = 0;
  if (static_cast<uint64_t>(nv) > meshio::max_vertices || !meshio::checked_mul(static_cast<uint64_t>(nv), 6, need) ||
      !meshio::checked_add(need, static_cast<uint64_t>(nf) * 2, need) || static_cast<uint64_t>(nf) > cur.remaining() ||
      need > cur.remaining() + 1)
    cur.fail("header declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces but only " +
             std::to_string(cur.remaining()) + " bytes follow");
  meshio::MeshBuilder mesh;
  mesh.reserve_vertices(static_cast<std::size_t>(nv));
  for (int64_t i = 0; i < nv; ++i) {
    const double x = cur.next_finite("vertex x");
    double yz[2];
    for (double& c : yz) {
      const std::string_view t = cur.token_on_line();
      if (t.empty()) cur.fail("vertex " + std::to_string(i) + " needs three coordinates on its line");
      c = cur.to_finite(t, "vertex coordinate");
    }
    mesh.add_vertex(x, yz[0], yz[1]);
    cur.end_line();  // colours, normals, texture coordinates
  }
  std::vector<int64_t> polygon;
  for (int64_t f = 0; f < nf; ++f) {
    const int64_t n = cur.next_integer("face vertex count");
    if (n < 0 || static_cast<uint64_t>(n) > (cur.remaining() + 1) / 2)
      cur.fail("face " + std::to_string(f) + " declares " + std::to_string(n) +
               " vertices, more than the line can hold");
    polygon.clear();
    for (int64_t k = 0; k < n; ++k) {
      const std::string_view t = cur.token_on_line();
      if (t.empty()) cur.fail("face " + std::to_string(f) + " lists fewer than its " + std::to_string(n) + " vertices");
      const int64_t v = cur.to_integer(t, "face vertex index");
      if (v < 0 || v >= nv)
        cur.fail("face vertex index " + std::to_string(v) + " out of range (" + std::to_string(nv) + " vertices)");
      polygon.push_back(v);
    }
    mesh.add_polygon(std::span<const int64_t>(polygon));
    cur.end_line();  // colour
  }
  PolyData out;
  out.mesh = mesh.finish(options.length_unit_m);
  return out;
}

PolyData read_off(const std::filesystem::path& path, const MeshReadOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "read_off");
  const meshio::FileBytes file(path);
  return parse_off(file.bytes(), path.string(), options);
}

}  // namespace msk::io
