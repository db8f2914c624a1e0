// OFF: the corpus cubes (plain, and COFF with colours), header variants and malformed input.
#include <io/off.hpp>

#include "mesh_test_util.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

using mesh_test::rejects;
using mesh_test::replace_once;

const auto parse = [](std::span<const std::byte> b, const std::string& name) { return msk::io::parse_off(b, name); };

TEST(Off, CorpusCubes) {
  mesh_test::expect_cube(msk::io::read_off(mesh_test::corpus("mesh/cube.off")));
  mesh_test::expect_cube(msk::io::read_off(mesh_test::corpus("mesh/cube_colored.off")));
}

TEST(Off, HeaderVariantsAndPolygons) {
  const std::string body = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 1.5 0\n5 0 1 2 4 3\n3 0 1 2\n";
  for (const char* head : {"OFF\n5 2 0\n", "OFF 5 2 0\n", "OFF\n5 2\n", "NOFF\n5 2 0\n", "STCNOFF # c\n5 2 0\n"}) {
    const auto d = parse(mesh_test::as_bytes(std::string(head) + body), "v.off");
    EXPECT_EQ(d.mesh.vertex_count(), 5) << head;
    EXPECT_EQ(d.mesh.triangle_count(), 4) << head;
  }
}

TEST(OffMalformed, Corpus) {
  const std::string cube = mesh_test::read_text(mesh_test::corpus("mesh/cube.off"));
  for (std::size_t cut = 0; cut < cube.rfind("4 3 0 4 7"); cut += 5)
    EXPECT_TRUE(rejects(parse, cube.substr(0, cut), "cut.off")) << cut;
  for (const char* magic : {"OFX", "4OFF", "nOFF", "OFF BINARY", "XOFF", ""})
    EXPECT_TRUE(rejects(parse, replace_once(cube, "OFF\n", std::string(magic) + "\n"), "magic.off")) << magic;
  for (const char* counts : {"9 6 12", "8 7 12", "-1 6 12", "8 -6 12", "99999999999 6 12", "8 99999999999 0",
                             "99999999999999999999 6 0", "8", "x 6 12", "8 6 x"})
    EXPECT_TRUE(rejects(parse, replace_once(cube, "8 6 12", counts), "counts.off")) << counts;
  EXPECT_TRUE(rejects(parse, replace_once(cube, "1 1 0\n", "1 1\n"), "short.off"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "1 1 0\n", "1 nan 0\n"), "nan.off"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "4 0 3 2 1", "4 0 3 2 8"), "idx.off"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "4 0 3 2 1", "4 0 3 -2 1"), "idx.off"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "4 0 3 2 1", "5 0 3 2 1"), "k.off"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "4 0 3 2 1", "99999999999 0 3 2 1"), "k.off"));
  EXPECT_TRUE(rejects(parse, replace_once(cube, "4 0 3 2 1", "4 0 3 2 1.5"), "k.off"));
}

TEST(OffMalformed, RandomDamageNeverCrashes) {
  std::mt19937 rng(11);
  for (const char* f : {"mesh/cube.off", "mesh/cube_colored.off"}) {
    const std::string text = mesh_test::read_text(mesh_test::corpus(f));
    for (int i = 0; i < 1000; ++i) ASSERT_TRUE(mesh_test::survives(parse, mesh_test::mutate(text, rng), "r.off")) << i;
  }
}

}  // namespace
