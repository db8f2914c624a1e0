#include <geometry/validation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "test_meshes.hpp"

namespace msk::geometry {
namespace {

using test::cube;
using test::make_mesh;

TEST(Validate, Cube) {
  const MeshReport r = validate(cube());
  EXPECT_EQ(r.vertex_count, 8);
  EXPECT_EQ(r.triangle_count, 12);
  EXPECT_EQ(r.edge_count, 18);
  EXPECT_EQ(r.boundary_edge_count, 0);
  EXPECT_EQ(r.non_manifold_edge_count, 0);
  EXPECT_EQ(r.non_manifold_vertex_count, 0);
  EXPECT_EQ(r.inconsistent_edge_count, 0);
  EXPECT_EQ(r.unreferenced_vertex_count, 0);
  EXPECT_EQ(r.repeated_index_triangle_count, 0);
  EXPECT_EQ(r.zero_area_triangle_count, 0);
  EXPECT_EQ(r.duplicate_triangle_count, 0);
  EXPECT_EQ(r.connected_components, 1);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.genus, 0);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.two_manifold);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_TRUE(r.outward_oriented);
  EXPECT_EQ(r.self_intersecting_pair_count, 0);
  EXPECT_DOUBLE_EQ(r.volume_m3, 1.0);
  EXPECT_DOUBLE_EQ(r.area_m2, 6.0);
}

TEST(Validate, VolumeIsTranslationInvariantAndScales) {
  // Far from the origin: the bbox-centre reference keeps the cancellation away. The edge
  // lengths are those of the rounded coordinates (differences are exact by Sterbenz).
  const TriangleMesh m = cube(0.01, {1000.0, -2000.0, 3000.0});
  const Eigen::RowVector3d edge = m.vertices.row(7) - m.vertices.row(0);
  const double volume = edge.prod();
  const double area = 2 * (edge.x() * edge.y() + edge.y() * edge.z() + edge.z() * edge.x());
  const MeshReport r = validate(m);
  EXPECT_NEAR(r.volume_m3, volume, volume * 1e-12);
  EXPECT_NEAR(r.area_m2, area, area * 1e-12);
}

TEST(Validate, Tetrahedron) {
  const MeshReport r = validate(test::tetrahedron());
  EXPECT_EQ(r.edge_count, 6);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.genus, 0);
  EXPECT_TRUE(r.outward_oriented);
  EXPECT_DOUBLE_EQ(r.volume_m3, 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.area_m2, 1.5 + std::sqrt(3.0) / 2.0);
}

TEST(Validate, TorusHasGenusOne) {
  const MeshReport r = validate(test::torus(2.0, 1.0, 16, 8));
  EXPECT_EQ(r.vertex_count, 128);
  EXPECT_EQ(r.triangle_count, 256);
  EXPECT_EQ(r.edge_count, 384);
  EXPECT_EQ(r.euler_characteristic, 0);
  EXPECT_EQ(r.genus, 1);
  EXPECT_TRUE(r.closed_two_manifold());
  EXPECT_TRUE(r.outward_oriented);
  EXPECT_EQ(r.self_intersecting_pair_count, 0);
  const double smooth = 2 * std::numbers::pi * std::numbers::pi * 2.0 * 1.0;  // 2 pi^2 R r^2
  EXPECT_LT(r.volume_m3, smooth);
  EXPECT_GT(r.volume_m3, 0.8 * smooth);
}

TEST(Validate, GenusSumsOverComponents) {
  const MeshReport r = validate(test::join(test::torus(), cube(1.0, {10, 0, 0})));
  EXPECT_EQ(r.connected_components, 2);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.genus, 1);
}

TEST(Validate, OpenCube) {
  TriangleMesh m = cube();
  m.triangles.conservativeResize(11, 3);
  const MeshReport r = validate(m);
  EXPECT_EQ(r.boundary_edge_count, 3);
  EXPECT_FALSE(r.closed);
  EXPECT_TRUE(r.two_manifold);
  EXPECT_FALSE(r.outward_oriented);
  EXPECT_EQ(r.euler_characteristic, 1);
  EXPECT_FALSE(r.genus.has_value());
}

TEST(Validate, OneFlippedTriangle) {
  TriangleMesh m = cube();
  std::swap(m.triangles(0, 1), m.triangles(0, 2));
  const MeshReport r = validate(m);
  EXPECT_EQ(r.inconsistent_edge_count, 3);
  EXPECT_FALSE(r.consistently_oriented);
  EXPECT_FALSE(r.outward_oriented);
  EXPECT_FALSE(r.genus.has_value());
  EXPECT_DOUBLE_EQ(r.volume_m3, 5.0 / 6.0);  // each triangle holds 1/12 of the cube
}

TEST(Validate, InwardCube) {
  TriangleMesh m = cube();
  m.triangles.col(1).swap(m.triangles.col(2));
  const MeshReport r = validate(m);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_FALSE(r.outward_oriented);
  EXPECT_DOUBLE_EQ(r.volume_m3, -1.0);
  EXPECT_EQ(r.genus, 0);
}

TEST(Validate, BowtieVertexIsNonManifold) {
  const TriangleMesh m = make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}},
                                   {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},  // the corner tetrahedron
                                    {0, 4, 5}, {0, 6, 4}, {0, 5, 6}, {4, 6, 5}});  // mirrored through 0
  const MeshReport r = validate(m);
  EXPECT_EQ(r.non_manifold_vertex_count, 1);
  EXPECT_EQ(r.non_manifold_edge_count, 0);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.two_manifold);
  EXPECT_FALSE(r.genus.has_value());
  EXPECT_EQ(r.connected_components, 1);
  EXPECT_EQ(r.euler_characteristic, 3);
  EXPECT_EQ(r.self_intersecting_pair_count, 0);
  EXPECT_DOUBLE_EQ(r.volume_m3, 1.0 / 3.0);
}

TEST(Validate, FlapAsShipped) {
  const MeshReport r = validate(test::cube_with_flap());
  EXPECT_EQ(r.vertex_count, 10);
  EXPECT_EQ(r.triangle_count, 16);
  EXPECT_EQ(r.zero_area_triangle_count, 2);
  EXPECT_EQ(r.repeated_index_triangle_count, 0);
  EXPECT_EQ(r.non_manifold_edge_count, 1);
  EXPECT_EQ(r.non_manifold_vertex_count, 2);
  EXPECT_EQ(r.boundary_edge_count, 0);
  EXPECT_EQ(r.inconsistent_edge_count, 0);
  EXPECT_TRUE(r.closed);
  EXPECT_FALSE(r.two_manifold);
  EXPECT_EQ(r.euler_characteristic, 3);
  EXPECT_FALSE(r.genus.has_value());
  EXPECT_EQ(r.self_intersecting_pair_count, 1);  // the two coincident flap faces
  EXPECT_DOUBLE_EQ(r.volume_m3, 1.0);            // a zero-volume flap
}

TEST(Validate, RepeatedIndexAndDuplicatesAndUnreferenced) {
  TriangleMesh m = cube();
  m.vertices.conservativeResize(9, 3);
  m.vertices.row(8) << 5, 5, 5;
  m.triangles.conservativeResize(14, 3);
  m.triangles.row(12) << 0, 0, 1;
  m.triangles.row(13) << 3, 0, 2;  // same vertex set as row 0, same orientation
  const MeshReport r = validate(m);
  EXPECT_EQ(r.repeated_index_triangle_count, 1);
  EXPECT_EQ(r.duplicate_triangle_count, 1);
  EXPECT_EQ(r.unreferenced_vertex_count, 1);
  EXPECT_FALSE(r.two_manifold);
  EXPECT_EQ(r.non_manifold_edge_count, 3);
  EXPECT_EQ(r.self_intersecting_pair_count, 1);  // coincident copies
}

MeshReport two_triangles(const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3i>& t) {
  return validate(make_mesh(v, t));
}

TEST(SelfIntersections, PiercingTriangles) {
  EXPECT_EQ(two_triangles({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {-1, -1, 0.3}},
                          {{0, 1, 2}, {3, 4, 5}})
                .self_intersecting_pair_count,
            1);
  EXPECT_EQ(two_triangles({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {5, 5, -1}, {5, 5, 1}, {4, 4, 0.3}}, {{0, 1, 2}, {3, 4, 5}})
                .self_intersecting_pair_count,
            0);
}

TEST(SelfIntersections, FoldedAcrossASharedEdge) {
  EXPECT_EQ(two_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0.5, 0}}, {{0, 1, 2}, {1, 0, 3}})
                .self_intersecting_pair_count,
            1);
  // Same edge, other side of it: an ordinary flat pair.
  EXPECT_EQ(two_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, -0.5, 0}}, {{0, 1, 2}, {1, 0, 3}})
                .self_intersecting_pair_count,
            0);
}

TEST(SelfIntersections, OverlapAroundASharedVertex) {
  EXPECT_EQ(two_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.2, 1, 0}}, {{0, 1, 2}, {0, 3, 4}})
                .self_intersecting_pair_count,
            1);
  EXPECT_EQ(two_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}}, {{0, 1, 2}, {0, 3, 4}})
                .self_intersecting_pair_count,
            0);
}

TEST(SelfIntersections, TouchingThroughAnUnmergedDuplicateCounts) {
  EXPECT_EQ(two_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {-1, 0, 0}, {0, -1, 0}}, {{0, 1, 2}, {3, 4, 5}})
                .self_intersecting_pair_count,
            1);
}

TEST(SelfIntersections, CanBeSwitchedOff) {
  EXPECT_FALSE(validate(cube(), {.self_intersections = false}).self_intersecting_pair_count.has_value());
}

TEST(Validate, RejectsBadIndicesAndNaN) {
  TriangleMesh m = cube();
  m.triangles(5, 0) = -1;
  EXPECT_THROW(validate(m), std::invalid_argument);
  TriangleMesh n = cube();
  n.vertices(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(validate(n), std::invalid_argument);
}

TEST(Validate, EmptyMesh) {
  const MeshReport r = validate(TriangleMesh{});
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.connected_components, 0);
  EXPECT_EQ(r.volume_m3, 0);
  EXPECT_EQ(r.self_intersecting_pair_count, 0);
}

TEST(Validate, TextReport) {
  const std::string text = to_text(validate(test::torus()));
  EXPECT_NE(text.find("genus: 1\n"), std::string::npos) << text;
  EXPECT_NE(text.find("closed: yes\n"), std::string::npos) << text;
  EXPECT_NE(text.find("self-intersecting triangle pairs: 0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("cm^3"), std::string::npos) << text;
  const std::string open = to_text(validate(cube(), {.self_intersections = false}));
  EXPECT_NE(open.find("self-intersecting triangle pairs: not checked"), std::string::npos) << open;
}

}  // namespace
}  // namespace msk::geometry
