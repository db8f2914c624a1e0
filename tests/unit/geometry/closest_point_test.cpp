#include <geometry/closest_point.hpp>

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "test_meshes.hpp"

namespace msk::geometry {
namespace {

TEST(ClosestPoint, AgreesWithTheTree) {
  // A closed torus and cubes touching at a corner (not a 2-manifold), queried from inside,
  // outside and near the surface: the same distance as the tree's, a point on the triangle given.
  TriangleMesh cubes = test::join(test::cube(0.04), test::cube(0.04, Eigen::Vector3d(0.04, 0.04, 0.04)));
  for (const TriangleMesh& mesh : {test::torus(0.05, 0.02, 48, 24), cubes}) {
    const AabbTree tree(mesh);
    std::mt19937 random(11);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    for (int n = 0; n < 500; ++n) {
      const Eigen::Vector3d p(u(random), u(random), 0.5 * u(random));
      const ClosestPoint mine = closest_point(mesh, p), theirs = tree.closest_point(p);
      EXPECT_NEAR(mine.distance, theirs.distance, 1e-12) << p.transpose();
      EXPECT_NEAR((mine.point - p).norm(), mine.distance, 1e-12);
      ASSERT_GE(mine.triangle, 0);
      // The point lies in the plane of the triangle it names.
      const auto t = mesh.triangles.row(mine.triangle);
      const Eigen::Vector3d a = mesh.vertices.row(t(0)), b = mesh.vertices.row(t(1)), c = mesh.vertices.row(t(2));
      EXPECT_NEAR((mine.point - a).dot((b - a).cross(c - a).normalized()), 0, 1e-12);
    }
  }
}

TEST(ClosestPoint, FeatureOfEachVoronoiRegion) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(nearest_on_triangle({-1, -1, 0.5}, a, b, c).feature, corner0);
  EXPECT_EQ(nearest_on_triangle({2, -0.1, 0}, a, b, c).feature, corner0 + 1);
  EXPECT_EQ(nearest_on_triangle({-0.1, 2, 0}, a, b, c).feature, corner0 + 2);
  EXPECT_EQ(nearest_on_triangle({0.5, -1, 0}, a, b, c).feature, side0);
  EXPECT_EQ(nearest_on_triangle({1, 1, 0}, a, b, c).feature, side0 + 1);
  EXPECT_EQ(nearest_on_triangle({-1, 0.5, 0}, a, b, c).feature, side0 + 2);
  const auto in = nearest_on_triangle({0.2, 0.3, 0.7}, a, b, c);
  EXPECT_EQ(in.feature, face);
  EXPECT_TRUE(in.point.isApprox(Eigen::Vector3d(0.2, 0.3, 0), 1e-15));
}

TEST(ClosestPoint, RefusesBadInput) {
  const TriangleMesh cube = test::cube(0.04);
  EXPECT_THROW(closest_point(cube, Eigen::Vector3d(std::nan(""), 0, 0)), std::invalid_argument);
  TriangleMesh flat = cube;
  flat.vertices.setZero();
  EXPECT_THROW(closest_point(flat, Eigen::Vector3d::Zero()), std::invalid_argument);
  TriangleMesh broken = cube;
  broken.triangles(0, 0) = 99;
  EXPECT_THROW(closest_point(broken, Eigen::Vector3d::Zero()), std::invalid_argument);
}

}  // namespace
}  // namespace msk::geometry
