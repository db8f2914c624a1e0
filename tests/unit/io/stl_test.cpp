// STL: the ASCII corpus cube, binary write→read round trips, format detection and a
// malformed corpus generated from valid files.
#include <io/stl.hpp>

#include "mesh_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace {

using mesh_test::rejects;
using mesh_test::replace_once;

const auto parse = [](std::span<const std::byte> b, const std::string& name) { return msk::io::parse_stl(b, name); };

// A mesh with float-exact coordinates whose vertices are numbered in order of first use in
// the triangle list, as an STL reader numbers them.
msk::geometry::TriangleMesh grid(int n) {
  msk::geometry::TriangleMesh m;
  m.vertices.resize((n + 1) * (n + 1), 3);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) m.vertices.row(i * (n + 1) + j) << i / 64.0, j / 32.0, (i * j % 5) / 128.0;
  m.triangles.resize(2 * n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j;
      m.triangles.row(2 * (i * n + j)) << a, a + 1, a + n + 2;
      m.triangles.row(2 * (i * n + j) + 1) << a, a + n + 2, a + n + 1;
    }
  // Renumber by first use.
  std::vector<int> map(m.vertices.rows(), -1);
  msk::geometry::TriangleMesh r;
  r.vertices.resize(m.vertices.rows(), 3);
  r.triangles.resize(m.triangles.rows(), 3);
  int next = 0;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      int& v = map[m.triangles(t, k)];
      if (v < 0) {
        v = next++;
        r.vertices.row(v) = m.vertices.row(m.triangles(t, k));
      }
      r.triangles(t, k) = v;
    }
  return r;
}

TEST(Stl, AsciiCorpusCubeWeldsCorners) {
  const auto d = msk::io::read_stl(mesh_test::corpus("mesh/cube_ascii.stl"));
  mesh_test::expect_cube_geometry(d);
  const auto mm = msk::io::read_stl(mesh_test::corpus("mesh/cube_ascii.stl"), {.length_unit_m = 0.001});
  EXPECT_EQ(mm.mesh.vertices.maxCoeff(), 0.001);
}

TEST(Stl, BinaryCorpusCubeWithSolidHeader) {
  mesh_test::expect_cube_geometry(msk::io::read_stl(mesh_test::corpus("mesh/cube_binary.stl")));
}

TEST(Stl, AsciiVariants) {
  const std::string cube = mesh_test::read_text(mesh_test::corpus("mesh/cube_ascii.stl"));
  std::string upper = cube;
  for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  mesh_test::expect_cube_geometry(parse(mesh_test::as_bytes(upper), "upper.stl"));
  std::string crlf;
  for (const char c : cube) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  mesh_test::expect_cube_geometry(parse(mesh_test::as_bytes(crlf), "crlf.stl"));
  // Two solids in one file.
  const auto two = parse(mesh_test::as_bytes(cube + cube), "two.stl");
  EXPECT_EQ(two.mesh.triangle_count(), 24);
  EXPECT_EQ(two.mesh.vertex_count(), 8);
}

TEST(Stl, BinaryRoundTripIsExact) {
  mesh_test::TempDir tmp;
  const auto m = grid(30);
  msk::io::write_stl(tmp / "g.stl", m);
  EXPECT_EQ(std::filesystem::file_size(tmp / "g.stl"), 84 + 50 * static_cast<std::size_t>(m.triangle_count()));
  const auto r = msk::io::read_stl(tmp / "g.stl");
  EXPECT_TRUE(r.mesh.vertices == m.vertices);
  EXPECT_TRUE(r.mesh.triangles == m.triangles);
  // Millimetres in the file, metres in memory.
  const auto mm = msk::io::encode_stl(m, {.length_unit_m = 0.001});
  float x = 0;
  std::memcpy(&x, mm.data() + 84 + 12 + 12 * 2, 4);  // triangle 0, corner 2, x
  EXPECT_FLOAT_EQ(x, static_cast<float>(m.vertices(m.triangles(0, 2), 0) * 1000));
  EXPECT_TRUE(parse(mm, "mm.stl").mesh.vertices.isApprox(m.vertices * 1000));
}

TEST(Stl, BinaryNormalsAreUnit) {
  const auto bytes = msk::io::encode_stl(grid(2));
  for (std::size_t t = 0; t < 8; ++t) {
    float n[3];
    std::memcpy(n, bytes.data() + 84 + 50 * t, 12);
    EXPECT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-6);
  }
}

TEST(Stl, BinaryWhoseHeaderSaysSolidIsStillBinary) {
  auto bytes = msk::io::encode_stl(grid(3));
  std::memcpy(bytes.data(), "solid exported by some CAD", 26);
  EXPECT_EQ(parse(bytes, "solid.stl").mesh.triangle_count(), 18);
}

TEST(Stl, WriterRejectsBadInput) {
  EXPECT_THROW(msk::io::encode_stl(grid(2), {.header = "solid x"}), std::invalid_argument);
  EXPECT_THROW(msk::io::encode_stl(grid(2), {.header = std::string(81, 'h')}), std::invalid_argument);
  auto bad = grid(2);
  bad.triangles(0, 0) = -1;
  EXPECT_THROW(msk::io::encode_stl(bad), std::invalid_argument);
  EXPECT_THROW(msk::io::write_stl("/nonexistent-dir/a.stl", grid(2)), msk::io::IoError);
  EXPECT_THROW(msk::io::read_stl("/nonexistent-dir/a.stl"), msk::io::IoError);
}

TEST(StlMalformed, Binary) {
  const auto good = mesh_test::as_string(msk::io::encode_stl(grid(4)));
  for (std::size_t cut = 0; cut < good.size(); cut += 7)
    EXPECT_TRUE(rejects(parse, good.substr(0, cut), "cut.stl")) << cut;
  for (const uint32_t n : {0U, 31U, 33U, 0xffffffffU}) {
    std::string m = good;
    std::memcpy(m.data() + 80, &n, 4);
    EXPECT_TRUE(rejects(parse, m, "count.stl")) << n;
  }
  for (const float bad : {std::nanf(""), INFINITY}) {
    std::string m = good;
    std::memcpy(m.data() + 84 + 50 * 5 + 12 + 4, &bad, 4);
    EXPECT_TRUE(rejects(parse, m, "nan.stl"));
  }
  EXPECT_TRUE(rejects(parse, good + "x", "extra.stl"));
}

TEST(StlMalformed, Ascii) {
  const std::string cube = mesh_test::read_text(mesh_test::corpus("mesh/cube_ascii.stl"));
  for (std::size_t cut = 0; cut < cube.rfind("endsolid"); cut += 13)
    EXPECT_TRUE(rejects(parse, cube.substr(0, cut), "cut.stl")) << cut;
  EXPECT_TRUE(rejects(parse, "", "empty.stl"));
  EXPECT_TRUE(rejects(parse, "sold cube\n", "magic.stl"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "vertex 1 1 0", "vertex 1 x 0"), "num.stl"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "vertex 1 1 0", "vertex 1 nan 0"), "nan.stl"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "vertex 1 1 0", "vertex 1 1e999 0"), "inf.stl"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "vertex 1 1 0", "vertex 1 1"), "short.stl"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "endloop", "endlop"), "kw.stl"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "facet normal 0 0 0", "facet 0 0 0"), "kw.stl"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "endsolid cube", "endsolid cube\nfacet"), "tail.stl"));
}

TEST(StlMalformed, RandomDamageNeverCrashes) {
  const std::vector<std::string> files = {mesh_test::read_text(mesh_test::corpus("mesh/cube_ascii.stl")),
                                          mesh_test::as_string(msk::io::encode_stl(grid(3)))};
  std::mt19937 rng(1);
  for (const auto& f : files)
    for (int i = 0; i < 1000; ++i) ASSERT_TRUE(mesh_test::survives(parse, mesh_test::mutate(f, rng), "r.stl")) << i;
}

}  // namespace
