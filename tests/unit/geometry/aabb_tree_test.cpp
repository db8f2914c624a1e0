#include <geometry/aabb_tree.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "test_meshes.hpp"

namespace msk::geometry {
namespace {

using test::cube;

TEST(AabbTree, ClosestPointOnCube) {
  const AabbTree tree(cube());
  EXPECT_EQ(tree.size(), 12);
  EXPECT_TRUE(tree.closed());
  const ClosestPoint c = tree.closest_point({2.0, 0.25, 0.5});
  EXPECT_NEAR(c.point.x(), 1.0, 1e-15);
  EXPECT_NEAR(c.point.y(), 0.25, 1e-15);
  EXPECT_NEAR(c.point.z(), 0.5, 1e-15);
  EXPECT_NEAR(c.distance, 1.0, 1e-15);
  EXPECT_TRUE(c.triangle == 10 || c.triangle == 11) << c.triangle;  // the x = 1 face
  EXPECT_TRUE(tree.bounds().min().isApprox(Eigen::Vector3d::Zero()));
  EXPECT_TRUE(tree.bounds().max().isApprox(Eigen::Vector3d::Ones()));
  // Nearest to a corner from outside along its diagonal.
  const ClosestPoint corner = tree.closest_point({2.0, 2.0, 2.0});
  EXPECT_NEAR((corner.point - Eigen::Vector3d(1, 1, 1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(corner.distance, std::sqrt(3.0), 1e-15);
  // From inside: the nearest face.
  const ClosestPoint in = tree.closest_point({0.5, 0.5, 0.1});
  EXPECT_NEAR(in.distance, 0.1, 1e-15);
  EXPECT_TRUE(in.triangle == 0 || in.triangle == 1) << in.triangle;
}

TEST(AabbTree, InsideCube) {
  const AabbTree tree(cube());
  EXPECT_TRUE(tree.inside({0.5, 0.5, 0.5}));
  EXPECT_FALSE(tree.inside({1.5, 0.5, 0.5}));
  EXPECT_FALSE(tree.inside({-1e-9, 0.5, 0.5}));
  EXPECT_TRUE(tree.inside({1e-9, 0.5, 0.5}));
  EXPECT_EQ(tree.side({1.0, 0.5, 0.5}), Side::on_boundary);
  EXPECT_EQ(tree.side({1.0, 1.0, 1.0}), Side::on_boundary);  // a corner
  EXPECT_EQ(tree.side({0.5, 0.5, 0.0}), Side::on_boundary);  // on the face diagonal
  EXPECT_EQ(tree.side({0.0, 0.0, 0.0}), Side::on_boundary);
  EXPECT_EQ(tree.side({3.0, 3.0, 3.0}), Side::outside);
}

TEST(AabbTree, InsideAgreesWithTheCubeOnRandomPoints) {
  const AabbTree tree(cube());
  std::mt19937 random(7);
  std::uniform_real_distribution<double> coordinate(-0.5, 1.5);
  int inside = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(coordinate(random), coordinate(random), coordinate(random));
    const bool expected = (p.array() > 0.0).all() && (p.array() < 1.0).all();
    ASSERT_EQ(tree.inside(p), expected) << p.transpose();
    inside += expected;
  }
  EXPECT_GT(inside, 100);
}

TEST(AabbTree, InsideTorus) {
  const TriangleMesh torus = test::torus(2.0, 1.0, 32, 16);
  const AabbTree tree(torus);
  EXPECT_EQ(tree.side({0, 0, 0}), Side::outside);  // the hole
  EXPECT_EQ(tree.side({2, 0, 0}), Side::inside);   // a tube centre
  EXPECT_EQ(tree.side({0, -2, 0.5}), Side::inside);
  EXPECT_EQ(tree.side({0, 0, 1.5}), Side::outside);
  EXPECT_EQ(tree.side({3.5, 0, 0}), Side::outside);
  EXPECT_EQ(tree.side(torus.vertices.row(5).transpose()), Side::on_boundary);
  const ClosestPoint c = tree.closest_point({5, 0, 0});
  EXPECT_NEAR(c.distance, 2.0, 1e-12);  // the outer equator vertex (3, 0, 0)
}

TEST(AabbTree, ASearchFromAnyTriangleFindsTheSameNearestPoint) {
  const TriangleMesh torus = test::torus(2.0, 1.0, 32, 16);
  const AabbTree tree(torus);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-3.5, 3.5);
  std::uniform_int_distribution<Eigen::Index> row(-1, torus.triangle_count());  // both ends: not a row
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p(u(random), u(random), u(random) / 2);
    const ClosestPoint plain = tree.closest_point(p);
    const Eigen::Index hint = row(random);
    const ClosestPoint from = tree.closest_point(p, hint);
    ASSERT_EQ(from.distance, plain.distance) << "from triangle " << hint;
    EXPECT_LE((from.point - plain.point).norm(), 1e-12) << "from triangle " << hint;
    EXPECT_EQ(tree.signed_distance(p, hint).value, tree.signed_distance(p).value);
  }
}

// The pseudo-normal sign agrees with exact ray parity, near the surface (where closest points
// fall on edges and vertices) and far from it, on a convex and a non-convex genus-1 surface;
// with the orientation flipped the mesh is not outward and the sign falls back to parity.
TEST(AabbTree, SignedDistanceAgreesWithRayParity) {
  std::mt19937 random(11);
  for (const TriangleMesh& mesh : {cube(), test::torus(2.0, 1.0, 32, 16)}) {
    TriangleMesh flipped = mesh;
    flipped.triangles.col(1).swap(flipped.triangles.col(2));
    for (const TriangleMesh* m : std::initializer_list<const TriangleMesh*>{&mesh, &flipped}) {
      const AabbTree tree(*m);
      const Eigen::Vector3d lo = m->vertices.colwise().minCoeff(), hi = m->vertices.colwise().maxCoeff();
      std::uniform_real_distribution<double> unit(-0.2, 1.2);
      int inside = 0;
      for (int i = 0; i < 3000; ++i) {
        Eigen::Vector3d p;
        for (int k = 0; k < 3; ++k) p(k) = lo(k) + unit(random) * (hi(k) - lo(k));
        if (i % 3 == 0) {  // just off the surface, beside a vertex or an edge
          const Eigen::Index v = static_cast<Eigen::Index>(i) % m->vertex_count();
          p = m->vertices.row(v).transpose() + 1e-4 * Eigen::Vector3d(unit(random), unit(random), unit(random));
        }
        const Side side = tree.side(p);
        if (side == Side::on_boundary) continue;
        const SignedDistance d = tree.signed_distance(p);
        ASSERT_EQ(d.value < 0, side == Side::inside) << p.transpose();
        EXPECT_NEAR(std::abs(d.value), tree.closest_point(p).distance, 1e-15);
        inside += side == Side::inside;
      }
      EXPECT_GT(inside, 100);
    }
  }
}

TEST(AabbTree, DegenerateTrianglesAreLeftOut) {
  TriangleMesh m = cube();
  m.vertices.conservativeResize(9, 3);
  m.vertices.row(8) << 0.5, 0, 0;
  m.triangles.conservativeResize(14, 3);
  m.triangles.row(12) << 0, 8, 1;  // collinear
  m.triangles.row(13) << 2, 2, 3;  // repeated index
  const AabbTree tree(m);
  EXPECT_EQ(tree.size(), 12);
  EXPECT_FALSE(tree.closed());  // edges 0-8 and 8-1 have one triangle each
}

TEST(AabbTree, OpenMeshRefusesInside) {
  TriangleMesh m = cube();
  m.triangles.conservativeResize(11, 3);
  const AabbTree tree(m);
  EXPECT_FALSE(tree.closed());
  EXPECT_THROW((void)tree.inside({0.5, 0.5, 0.5}), std::logic_error);
  EXPECT_NO_THROW((void)tree.closest_point({0.5, 0.5, 0.5}));
}

TEST(AabbTree, NonManifoldButClosedSurfaceWorks) {
  // Two cubes sharing an edge: every edge has an even number of triangles.
  const TriangleMesh m = test::join(cube(), cube(1.0, {1, 1, 0}));
  TriangleMesh merged = m;
  // Weld the shared edge (cube 1 vertices 3 and 7 are cube 2 vertices 0 and 4).
  for (Eigen::Index i = 0; i < merged.triangles.size(); ++i) {
    int32_t& v = merged.triangles.data()[i];
    if (v == 8) v = 3;
    if (v == 12) v = 7;
  }
  const AabbTree tree(merged);
  EXPECT_TRUE(tree.closed());
  EXPECT_TRUE(tree.inside({0.5, 0.5, 0.5}));
  EXPECT_TRUE(tree.inside({1.5, 1.5, 0.5}));
  EXPECT_FALSE(tree.inside({1.5, 0.5, 0.5}));
}

TEST(AabbTree, CubesTouchingAtACornerGetTheRightSign) {
  // Every edge has two sides in opposite directions, but the shared corner has two fans: the
  // pseudo-normals are refused there and the sign falls back to ray parity.
  TriangleMesh merged = test::join(cube(), cube(1.0, {1, 1, 1}));
  for (Eigen::Index i = 0; i < merged.triangles.size(); ++i)
    if (int32_t& v = merged.triangles.data()[i]; v == 8) v = 7;  // cube 2's (0,0,0) is cube 1's (1,1,1)
  const AabbTree tree(merged);
  EXPECT_TRUE(tree.closed());
  EXPECT_LT(tree.signed_distance({0.5, 0.5, 0.5}).value, 0);
  EXPECT_LT(tree.signed_distance({1.5, 1.5, 1.5}).value, 0);
  EXPECT_LT(tree.signed_distance({0.9, 0.9, 0.9}).value, 0);
  EXPECT_GT(tree.signed_distance({1.1, 0.9, 1.1}).value, 0);
  EXPECT_GT(tree.signed_distance({0.9, 1.1, 0.9}).value, 0);
}

TEST(AabbTree, KnownBoundsGiveTheSignWhereTheyHoldOnlyOneSide) {
  const AabbTree tree(cube());
  // 0.2 outside the face x = 1: bounds that exclude −0.2 give +0.2, bounds that exclude +0.2
  // (wrong ones, against the precondition) give −0.2, which shows no side test was made.
  const Eigen::Vector3d outside(1.2, 0.5, 0.5);
  EXPECT_NEAR(tree.signed_distance(outside, 0.1, 0.5).value, 0.2, 1e-12);
  EXPECT_NEAR(tree.signed_distance(outside, -0.5, -0.1).value, -0.2, 1e-12);
  // Bounds holding both signs leave it to the side test.
  EXPECT_NEAR(tree.signed_distance(outside, -0.5, 0.5).value, 0.2, 1e-12);
  const Eigen::Vector3d inside(0.9, 0.5, 0.5);
  EXPECT_NEAR(tree.signed_distance(inside, -0.5, 0.5).value, -0.1, 1e-12);
  EXPECT_EQ(tree.signed_distance(inside, -0.5, 0.5).closest.point, tree.signed_distance(inside).closest.point);
  EXPECT_EQ(tree.signed_distance({1, 0.5, 0.5}, 0.1, 0.5).value, 0);  // on the surface
}

TEST(AabbTree, BadQueriesAndEmptyTree) {
  const AabbTree tree(cube());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)tree.closest_point({nan, 0, 0}), std::invalid_argument);
  EXPECT_THROW((void)tree.side({0, nan, 0}), std::invalid_argument);
  const AabbTree empty(TriangleMesh{});
  EXPECT_EQ(empty.size(), 0);
  EXPECT_FALSE(empty.closed());
  EXPECT_THROW((void)empty.closest_point({0, 0, 0}), std::logic_error);
  TriangleMesh bad = cube();
  bad.triangles(0, 0) = 99;
  EXPECT_THROW(AabbTree{bad}, std::invalid_argument);
}

TEST(AabbTree, SurvivesTheMeshAndMoves) {
  AabbTree moved = [] {
    TriangleMesh m = cube(2.0);
    AabbTree t(m);
    m.vertices.setZero();
    return t;
  }();
  AabbTree other(test::tetrahedron());
  other = std::move(moved);
  EXPECT_TRUE(other.inside({1.9, 1.9, 1.9}));
  EXPECT_NEAR(other.closest_point({3, 1, 1}).distance, 1.0, 1e-15);
}

}  // namespace
}  // namespace msk::geometry
