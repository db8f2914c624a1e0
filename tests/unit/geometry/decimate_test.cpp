#include <geometry/decimate.hpp>

#include <geometry/aabb_tree.hpp>
#include <geometry/validation.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "test_meshes.hpp"

namespace msk::geometry {
namespace {

/// An icosahedron subdivided `levels` times (20 * 4^levels triangles, outward oriented) with
/// vertex u on the unit sphere moved to radius(u) * u: a closed, bumpy, sphere-like surface.
TriangleMesh icosphere(int levels, const auto& radius) {
  const double g = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> v = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                                    {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<Eigen::Vector3i> t = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    const auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto [it, fresh] = midpoint.try_emplace(key, static_cast<int>(v.size()));
      if (fresh) v.push_back((v[static_cast<size_t>(a)] + v[static_cast<size_t>(b)]).normalized());
      return it->second;
    };
    std::vector<Eigen::Vector3i> finer;
    for (const Eigen::Vector3i& f : t) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      finer.insert(finer.end(), {{f[0], ab, ca}, {f[1], bc, ab}, {f[2], ca, bc}, {ab, bc, ca}});
    }
    t = std::move(finer);
  }
  for (auto& p : v) p *= radius(p);
  return test::make_mesh(v, t);
}

/// A 5 cm femoral-head-sized sphere with smooth bumps of up to 15 % of its radius.
double bumpy_radius(const Eigen::Vector3d& u) {
  return 0.05 * (1 + 0.15 * std::sin(3 * u.x()) * std::cos(2 * u.y()) + 0.05 * std::sin(5 * u.z()));
}

/// The largest distance from a vertex of `from` to the surface of `to`.
double max_vertex_distance(const TriangleMesh& from, const TriangleMesh& to) {
  const AabbTree tree(to);
  double worst = 0;
  for (Eigen::Index i = 0; i < from.vertex_count(); ++i)
    worst = std::max(worst, tree.closest_point(from.vertices.row(i).transpose()).distance);
  return worst;
}

TEST(Decimate, SphereToTenPercentStaysClosedWithItsVolumeAndShape) {
  const TriangleMesh sphere = icosphere(5, bumpy_radius);
  ASSERT_EQ(sphere.triangle_count(), 20480);
  const MeshReport before = validate(sphere);
  ASSERT_TRUE(before.closed_two_manifold());
  ASSERT_TRUE(before.outward_oriented);

  const TriangleMesh coarse = decimate(sphere, {.triangle_ratio = 0.1});
  EXPECT_LE(coarse.triangle_count(), 2048);
  EXPECT_GE(coarse.triangle_count(), 2000);
  const MeshReport after = validate(coarse);
  EXPECT_TRUE(after.closed_two_manifold()) << to_text(after);
  EXPECT_TRUE(after.outward_oriented) << to_text(after);
  EXPECT_EQ(after.genus, 0);
  EXPECT_EQ(after.unreferenced_vertex_count, 0);
  EXPECT_EQ(after.self_intersecting_pair_count, 0);
  EXPECT_NEAR(after.volume_m3, before.volume_m3, 0.02 * before.volume_m3);
  // Within 0.5 mm (1 % of the radius) both ways; the coarse edges are about 6 mm long.
  EXPECT_LT(max_vertex_distance(coarse, sphere), 5e-4);
  EXPECT_LT(max_vertex_distance(sphere, coarse), 5e-4);
}

TEST(Decimate, TorusKeepsItsGenus) {
  const TriangleMesh torus = test::torus(0.04, 0.015, 128, 64);
  const MeshReport before = validate(torus, {.self_intersections = false});
  const TriangleMesh coarse = decimate(torus, {.triangle_ratio = 0.1});
  const MeshReport after = validate(coarse);
  EXPECT_TRUE(after.closed_two_manifold()) << to_text(after);
  EXPECT_EQ(after.genus, 1);
  EXPECT_EQ(after.self_intersecting_pair_count, 0);
  EXPECT_LE(coarse.triangle_count(), torus.triangle_count() / 10 + 1);
  EXPECT_NEAR(after.volume_m3, before.volume_m3, 0.02 * before.volume_m3);
}

TEST(Decimate, StopsAtMinTriangles) {
  const TriangleMesh sphere = icosphere(4, bumpy_radius);
  const TriangleMesh coarse = decimate(sphere, {.triangle_ratio = 0.001, .min_triangles = 500});
  EXPECT_LE(coarse.triangle_count(), 500);
  EXPECT_GE(coarse.triangle_count(), 490);
  EXPECT_TRUE(validate(coarse).closed_two_manifold());
}

TEST(Decimate, RatioOneKeepsTheMesh) {
  const TriangleMesh sphere = icosphere(3, bumpy_radius);
  const TriangleMesh same = decimate(sphere, {.triangle_ratio = 1.0});
  EXPECT_EQ(same.triangle_count(), sphere.triangle_count());
  EXPECT_EQ(same.vertices, sphere.vertices);
  EXPECT_EQ(same.triangles, sphere.triangles);
}

TEST(Decimate, OpenFlatGridStaysFlatWithItsArea) {
  // A 0.1 m square in z = 0 as a 100 x 100 grid of quads (20000 triangles).
  constexpr int n = 100;
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> t;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) v.emplace_back(0.1 * i / n, 0.1 * j / n, 0);
  const auto id = [](int i, int j) { return (j * (n + 1)) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      t.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      t.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  const TriangleMesh grid = test::make_mesh(v, t);
  const TriangleMesh coarse = decimate(grid, {.triangle_ratio = 0.1});
  EXPECT_LE(coarse.triangle_count(), 2000);
  EXPECT_GE(coarse.triangle_count(), 1900);
  EXPECT_LT(coarse.vertices.col(2).cwiseAbs().maxCoeff(), 1e-12);
  const MeshReport after = validate(coarse);
  EXPECT_TRUE(after.two_manifold);
  EXPECT_TRUE(after.consistently_oriented);
  EXPECT_GT(after.boundary_edge_count, 0);
  EXPECT_NEAR(after.area_m2, 0.01, 0.01 * 0.01);
}

TEST(Decimate, DuplicatesANonManifoldVertex) {
  // Two cubes touching at one corner: the first cube's vertex 7 is the second cube's vertex 0.
  TriangleMesh bowtie = test::join(test::cube(), test::cube(1.0, Eigen::Vector3d(1, 1, 1)));
  for (Eigen::Index i = 12; i < 24; ++i)
    for (int k = 0; k < 3; ++k)
      if (bowtie.triangles(i, k) == 8) bowtie.triangles(i, k) = 7;
  ASSERT_EQ(validate(bowtie).non_manifold_vertex_count, 1);
  const TriangleMesh out = decimate(bowtie);
  const MeshReport report = validate(out);
  EXPECT_TRUE(report.closed_two_manifold()) << to_text(report);
  EXPECT_EQ(report.connected_components, 2);
  EXPECT_EQ(out.vertex_count(), 16);  // 15 used vertices, the shared corner split in two
  EXPECT_EQ(out.triangle_count(), 24);
}

TEST(Decimate, DropsRepeatedIndexTrianglesAndUnusedVertices) {
  TriangleMesh m = test::cube();
  m.vertices.conservativeResize(9, 3);
  m.vertices.row(8) << 5, 5, 5;  // unused
  m.triangles.conservativeResize(13, 3);
  m.triangles.row(12) << 0, 0, 3;
  const TriangleMesh out = decimate(m);
  EXPECT_EQ(out.vertex_count(), 8);
  EXPECT_EQ(out.triangle_count(), 12);
  EXPECT_TRUE(validate(out).closed_two_manifold());
}

TEST(Decimate, RejectsBadOptionsAndMeshes) {
  const TriangleMesh cube = test::cube();
  for (const double ratio : {0.0, -0.1, 1.5, std::numeric_limits<double>::quiet_NaN()})
    EXPECT_THROW(decimate(cube, {.triangle_ratio = ratio}), std::invalid_argument) << ratio;
  EXPECT_THROW(decimate(cube, {.min_triangles = -1}), std::invalid_argument);

  TriangleMesh bad_index = cube;
  bad_index.triangles(3, 1) = 8;
  EXPECT_THROW(decimate(bad_index), std::invalid_argument);
  TriangleMesh bad_vertex = cube;
  bad_vertex.vertices(2, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(decimate(bad_vertex), std::invalid_argument);
  EXPECT_THROW(decimate(TriangleMesh{}), std::invalid_argument);
  EXPECT_THROW(decimate(test::make_mesh({{0, 0, 0}, {1, 0, 0}}, {{0, 1, 1}})), std::invalid_argument);
}

}  // namespace
}  // namespace msk::geometry
