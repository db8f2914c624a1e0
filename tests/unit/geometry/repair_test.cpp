#include <geometry/repair.hpp>
#include <geometry/validation.hpp>

#include <gtest/gtest.h>

#include <limits>

#include "test_meshes.hpp"

namespace msk::geometry {
namespace {

using test::cube;
using test::cube_with_flap;

TEST(Repair, CleanCubeIsUntouched) {
  TriangleMesh m = cube();
  const TriangleMesh original = m;
  const RepairReport r = repair(m);
  EXPECT_EQ(r.merged_vertices, 0);
  EXPECT_EQ(r.removed_triangles(), 0);
  EXPECT_EQ(r.removed_vertices(), 0);
  EXPECT_EQ(m.vertices, original.vertices);
  EXPECT_EQ(m.triangles, original.triangles);
  ASSERT_EQ(r.vertex_map.size(), 8u);
  for (int32_t i = 0; i < 8; ++i) EXPECT_EQ(r.vertex_map[static_cast<size_t>(i)], i);
  ASSERT_EQ(r.kept_triangles.size(), 12u);
}

TEST(Repair, FlapIsRemovedAndCubeRestored) {
  TriangleMesh m = cube_with_flap();
  const RepairReport r = repair(m);
  EXPECT_EQ(r.merged_vertices, 1);
  EXPECT_EQ(r.repeated_index_triangles, 2);
  EXPECT_EQ(r.zero_area_triangles, 0);
  EXPECT_EQ(r.duplicate_triangles, 0);
  EXPECT_EQ(r.opposite_pairs, 1);
  EXPECT_EQ(r.unreferenced_vertices, 1);
  EXPECT_EQ(r.removed_triangles(), 4);
  EXPECT_EQ(m.vertices, cube().vertices);
  EXPECT_EQ(m.triangles, cube().triangles);
  EXPECT_EQ(r.vertex_map[8], -1);
  EXPECT_EQ(r.vertex_map[9], -1);
  const MeshReport v = validate(m);
  EXPECT_TRUE(v.closed_two_manifold());
  EXPECT_EQ(v.genus, 0);
}

TEST(Repair, ZeroAreaTriangleWithDistinctIndicesIsDropped) {
  TriangleMesh c = cube();
  TriangleMesh m;
  m.vertices.resize(9, 3);
  m.vertices << c.vertices, 0.5, 0.0, 0.0;  // midpoint of edge 0-1
  m.triangles.resize(13, 3);
  m.triangles << c.triangles, 0, 8, 1;
  const RepairReport r = repair(m);
  EXPECT_EQ(r.zero_area_triangles, 1);
  EXPECT_EQ(r.repeated_index_triangles, 0);
  EXPECT_EQ(r.unreferenced_vertices, 1);
  EXPECT_EQ(m.triangle_count(), 12);
  EXPECT_EQ(m.vertex_count(), 8);

  TriangleMesh kept = m;
  kept.vertices.conservativeResize(9, 3);
  kept.vertices.row(8) << 0.5, 0.0, 0.0;
  kept.triangles.conservativeResize(13, 3);
  kept.triangles.row(12) << 0, 8, 1;
  const RepairReport off = repair(kept, {.drop_zero_area = false});
  EXPECT_EQ(off.zero_area_triangles, 0);
  EXPECT_EQ(kept.triangle_count(), 13);
}

TEST(Repair, DuplicatesKeepTheFirstCopy) {
  TriangleMesh c = cube();
  TriangleMesh m = c;
  m.triangles.conservativeResize(15, 3);
  m.triangles.row(12) << 2, 3, 0;  // same orientation as row 0, rotated
  m.triangles.row(13) << 0, 2, 3;  // exact copy of row 0
  m.triangles.row(14) << 1, 5, 0;  // same orientation as row 4
  const RepairReport r = repair(m);
  EXPECT_EQ(r.duplicate_triangles, 3);
  EXPECT_EQ(r.opposite_pairs, 0);
  EXPECT_EQ(m.triangles, c.triangles);
  EXPECT_EQ(r.kept_triangles, (std::vector<int32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
}

TEST(Repair, OppositePairsCancelThenDuplicatesCollapse) {
  TriangleMesh m = cube();
  m.triangles.conservativeResize(15, 3);
  m.triangles.row(12) << 0, 3, 2;  // opposite of row 0
  m.triangles.row(13) << 3, 2, 0;  // the same opposite, rotated
  m.triangles.row(14) << 2, 0, 3;  // and again
  const RepairReport r = repair(m);
  // One pair cancels (row 0 with the last opposite), the earliest left-over copy (row 12) stays.
  EXPECT_EQ(r.opposite_pairs, 1);
  EXPECT_EQ(r.duplicate_triangles, 1);
  ASSERT_EQ(m.triangle_count(), 12);
  EXPECT_EQ(r.kept_triangles.front(), 1);
  EXPECT_EQ(r.kept_triangles.back(), 12);
  const MeshReport v = validate(m);
  EXPECT_EQ(v.inconsistent_edge_count, 3);  // one face triangle flipped

  TriangleMesh only_duplicates = cube();
  only_duplicates.triangles.conservativeResize(13, 3);
  only_duplicates.triangles.row(12) << 0, 3, 2;
  const RepairReport keep_pairs = repair(only_duplicates, {.drop_opposite_pairs = false});
  EXPECT_EQ(keep_pairs.opposite_pairs, 0);
  EXPECT_EQ(only_duplicates.triangle_count(), 13);
}

TEST(Repair, MergeToleranceIsRelativeToTheDiagonal) {
  TriangleMesh c = cube();
  TriangleMesh m;
  m.vertices.resize(9, 3);
  m.vertices << c.vertices, 1.0 + 1e-13, 1.0, 1.0;  // 1e-13 from vertex 7 (diagonal sqrt 3)
  m.triangles = c.triangles;
  m.triangles(2, 2) = 8;  // triangle (4, 5, 7) now uses the near copy
  TriangleMesh exact = m;
  const RepairReport near = repair(m);  // default 1e-12 relative: merges
  EXPECT_EQ(near.merged_vertices, 1);
  EXPECT_EQ(near.unreferenced_vertices, 0);
  EXPECT_EQ(m.triangles, c.triangles);
  const RepairReport none = repair(exact, {.merge_tolerance_relative = 0});
  EXPECT_EQ(none.merged_vertices, 0);
  EXPECT_EQ(exact.vertex_count(), 9);
  // Unmerged, the near copy opens the edges 5-8, 8-4, 5-7 and 7-4.
  EXPECT_EQ(validate(exact).boundary_edge_count, 4);
}

TEST(Repair, MergedVertexTakesTheFirstPosition) {
  TriangleMesh m = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}}, {{0, 1, 2}, {0, 2, 3}});
  const RepairReport r = repair(m, {.drop_duplicates = false, .drop_opposite_pairs = false});
  EXPECT_EQ(r.merged_vertices, 1);
  EXPECT_EQ(r.vertex_map, (std::vector<int32_t>{0, 1, 2, 1}));
  EXPECT_EQ(m.vertex_count(), 3);
  EXPECT_EQ(m.triangle_count(), 2);
  EXPECT_EQ(m.triangles(1, 0), 0);
  EXPECT_EQ(m.triangles(1, 1), 2);
  EXPECT_EQ(m.triangles(1, 2), 1);
}

TEST(Repair, NegativeZeroMergesWithZero) {
  TriangleMesh m = test::make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-0.0, 0, -0.0}}, {{0, 1, 2}, {3, 2, 1}});
  EXPECT_EQ(repair(m, {.merge_tolerance_relative = 0}).merged_vertices, 1);
}

TEST(Repair, UnreferencedKeptWhenAsked) {
  TriangleMesh m = cube_with_flap();
  const RepairReport r = repair(m, {.drop_unreferenced = false});
  EXPECT_EQ(r.unreferenced_vertices, 0);
  EXPECT_EQ(m.vertex_count(), 9);  // vertex 9 merged into 8, 8 kept though unused
  EXPECT_EQ(r.vertex_map[9], 8);
}

TEST(Repair, RejectsBadInput) {
  TriangleMesh m = cube();
  m.triangles(3, 1) = 8;
  EXPECT_THROW(repair(m), std::invalid_argument);
  TriangleMesh n = cube();
  n.vertices(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(repair(n), std::invalid_argument);
  TriangleMesh o = cube();
  EXPECT_THROW(repair(o, {.merge_tolerance_relative = -1}), std::invalid_argument);
}

TEST(Repair, EmptyMesh) {
  TriangleMesh m;
  const RepairReport r = repair(m);
  EXPECT_EQ(r.removed_triangles(), 0);
  EXPECT_EQ(m.vertex_count(), 0);
}

}  // namespace
}  // namespace msk::geometry
