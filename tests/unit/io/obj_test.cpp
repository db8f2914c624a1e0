// OBJ: the corpus cube (every corner form, negative indices, skipped statements), n-gons,
// and malformed input.
#include <io/obj.hpp>

#include "mesh_test_util.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

using mesh_test::rejects;

const auto parse = [](std::span<const std::byte> b, const std::string& name) { return msk::io::parse_obj(b, name); };

msk::io::PolyData parse_text(const std::string& text) { return parse(mesh_test::as_bytes(text), "t.obj"); }

TEST(Obj, CorpusCube) {
  mesh_test::expect_cube(msk::io::read_obj(mesh_test::corpus("mesh/cube.obj")));
  const auto cm = msk::io::read_obj(mesh_test::corpus("mesh/cube.obj"), {.length_unit_m = 0.01});
  EXPECT_DOUBLE_EQ(cm.mesh.vertices(6, 2), 0.01);
}

TEST(Obj, HexagonIsFanTriangulated) {
  const auto d = parse_text("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 2 0\nv -1 1 0\nf 1 2 3 4 5 6\nf -6 -5 -4\n");
  ASSERT_EQ(d.mesh.triangle_count(), 5);
  EXPECT_EQ(d.mesh.triangles.row(3), Eigen::RowVector3i(0, 4, 5).cast<int32_t>().eval());
  EXPECT_EQ(d.mesh.triangles.row(4), Eigen::RowVector3i(0, 1, 2).cast<int32_t>().eval());
}

TEST(Obj, EmptyAndCommentOnly) {
  EXPECT_EQ(parse_text("").mesh.vertex_count(), 0);
  EXPECT_EQ(parse_text("# nothing\n\n   \n").mesh.triangle_count(), 0);
}

TEST(ObjMalformed, Corpus) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";
  for (const char* face : {"f 0 1 2", "f 1 2 4", "f 1 2 -4", "f 1 2 99999999999", "f 1 2 99999999999999999999",
                           "f 1/2 2 3", "f 1//2 2 3", "f 1/1/1/1 2 3", "f a b c", "f 1 2 3.5", "f 1 2 -"})
    EXPECT_TRUE(rejects(parse, v + face + "\n", "face.obj")) << face;
  for (const char* vertex : {"v 1 2", "v 1 nan 2", "v 1 2 inf", "v 1 2 1e999", "v x 1 2", "v", "v 1 2 3x"})
    EXPECT_TRUE(rejects(parse, v + vertex + "\n", "vertex.obj")) << vertex;
  EXPECT_TRUE(rejects(parse, "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", "order.obj"));
  EXPECT_TRUE(rejects(parse, std::string("v 0 0 0\nv 1\0 0 0\n", 18), "nul.obj"));
  try {
    parse(mesh_test::as_bytes(v + "\n\nf 1 2 4\n"), "line.obj");
    FAIL();
  } catch (const msk::io::ParseError& e) {
    EXPECT_EQ(e.kind(), msk::io::Position::line);
    EXPECT_EQ(e.where(), 8U) << e.what();
  }
}

TEST(ObjMalformed, RandomDamageNeverCrashes) {
  const std::string cube = mesh_test::read_text(mesh_test::corpus("mesh/cube.obj"));
  std::mt19937 rng(7);
  for (int i = 0; i < 2000; ++i) ASSERT_TRUE(mesh_test::survives(parse, mesh_test::mutate(cube, rng), "r.obj")) << i;
}

}  // namespace
