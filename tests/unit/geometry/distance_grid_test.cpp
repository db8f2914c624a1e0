#include <geometry/distance_grid.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "test_meshes.hpp"

namespace msk::geometry {
namespace {

TEST(DistanceGrid, BoundsHoldTheExactDistance) {
  // A closed 2-manifold (pseudo-normal sides), and cubes touching at a corner (not a
  // 2-manifold: ray-parity sides) with a third overlapping one, as in the LHDL pelvis.
  const TriangleMesh torus = test::torus(0.05, 0.02, 48, 24);
  TriangleMesh cubes = test::join(test::cube(0.04), test::cube(0.04, Eigen::Vector3d(0.04, 0.04, 0.04)));
  for (Eigen::Index i = 0; i < cubes.triangles.size(); ++i)
    if (int32_t& v = cubes.triangles.data()[i]; v == 8) v = 7;  // the shared corner
  cubes = test::join(cubes, test::cube(0.04, Eigen::Vector3d(-0.02, 0.01, 0.01)));
  for (const TriangleMesh* mesh : {&torus, static_cast<const TriangleMesh*>(&cubes)}) {
    const AabbTree tree(*mesh);
    DistanceGrid grid(tree, 0.002);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> u(-0.08, 0.08);
    const auto point = [&u](std::mt19937& r) {
      const double x = u(r), y = u(r), z = 0.3 * u(r);
      return Eigen::Vector3d(x, y, z);
    };
    int certain = 0;
    for (int n = 0; n < 3000; ++n) {
      const Eigen::Vector3d p = point(random);
      const double exact = tree.signed_distance(p).value;
      const auto b = grid.bounds(p);
      EXPECT_LE(b.lower, exact + 1e-12) << p.transpose();
      EXPECT_GE(b.upper, exact - 1e-12) << p.transpose();
      EXPECT_LE(b.upper - b.lower, 2 * 0.002 * std::sqrt(3.0) / 2 + 1e-11);
      if (b.lower > 0 || b.upper < 0) ++certain;
    }
    EXPECT_GT(certain, 2000);  // most of these points lie more than a node's reach from the surface
    // Dense walks through the surfaces, so that each new node has computed neighbours whose
    // values give its side: the bounds hold there too.
    for (const double y : {0.001, 0.02, 0.039, 0.041}) {
      for (double x = -0.08; x <= 0.08; x += 0.0004) {
        const Eigen::Vector3d p(x, y, 0.01 + 0.1 * x);
        const double exact = tree.signed_distance(p).value;
        const auto b = grid.bounds(p);
        EXPECT_LE(b.lower, exact + 1e-12) << p.transpose();
        EXPECT_GE(b.upper, exact - 1e-12) << p.transpose();
      }
    }
    // The same points again compute no new node.
    const size_t nodes = grid.nodes();
    std::mt19937 again(7);
    for (int n = 0; n < 3000; ++n) {
      (void)grid.bounds(point(again));
    }
    EXPECT_EQ(grid.nodes(), nodes);
  }
}

TEST(DistanceGrid, RefusesOpenMeshesAndBadSpacing) {
  const AabbTree cube(test::cube());
  EXPECT_THROW(DistanceGrid(cube, 0.0), std::invalid_argument);
  EXPECT_THROW(DistanceGrid(cube, -1.0), std::invalid_argument);
  TriangleMesh open = test::cube();
  open.triangles.conservativeResize(open.triangles.rows() - 1, 3);
  const AabbTree open_tree(open);
  EXPECT_THROW(DistanceGrid(open_tree, 0.01), std::invalid_argument);
}

}  // namespace
}  // namespace msk::geometry
