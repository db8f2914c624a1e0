// The decomposition on a cylinder phantom with the parallel template: fibres straight and
// parallel to the axis, spread over the cross-section, as long as the cylinder; bad input.
#include <fibres/decomposition.hpp>
#include <geometry/aabb_tree.hpp>

#include <gtest/gtest.h>

#include "cylinder_phantom.hpp"
#include "support/expect_invalid.hpp"

#include <cmath>
#include <string>

namespace {

using namespace msk;

constexpr double kRadius = 0.02, kLength = 0.2;

std::vector<model::Landmark> cap_area(double z) { return test_data::cap_area(kRadius, z); }

TEST(Decomposition, CylinderParallelFibresAreStraightEvenAndFullLength) {
  const auto cylinder = test_data::make_cylinder(kRadius, kLength, 24, 40, false);
  const auto set = fibres::decompose(cylinder.mesh, cap_area(0), cap_area(kLength), {.fibres = 100, .segments = 15});
  ASSERT_EQ(set.fibres.size(), 100u);
  EXPECT_EQ(set.multi_loop_levels, 0);
  double worst_lateral = 0, worst_length = 0, min_gap = 1, max_reach = 0;
  for (const auto& f : set.fibres) {
    ASSERT_EQ(f.points.size(), 16u);
    EXPECT_NEAR(f.points.front().z(), 0.0, 1e-12);
    EXPECT_NEAR(f.points.back().z(), kLength, 1e-12);
    for (const auto& p : f.points)  // parallel to the axis: one (x, y) along the fibre
      worst_lateral = std::max(worst_lateral, (p - f.points[8]).head<2>().norm());
    worst_length = std::max(worst_length, std::abs(f.length_m - kLength) / kLength);
    max_reach = std::max(max_reach, f.points[8].head<2>().norm());
    for (const auto& g : set.fibres)
      if (&g != &f) min_gap = std::min(min_gap, (g.points[8] - f.points[8]).norm());
  }
  const double ideal = std::sqrt(M_PI * kRadius * kRadius / 100);
  std::printf(
      "cylinder 100 x 15: worst lateral deviation %.3f mm, worst length error %.3f %%, smallest gap %.2f mm "
      "(even spacing %.2f mm), widest fibre at %.1f mm of %.1f, %.2f ms\n",
      1e3 * worst_lateral, 100 * worst_length, 1e3 * min_gap, 1e3 * ideal, 1e3 * max_reach, 1e3 * kRadius,
      1e3 * set.seconds);
  EXPECT_LE(worst_lateral, 1e-3);  // within the 1 mm grid of the cap areas the ends snap to
  EXPECT_LE(worst_length, 0.005);
  EXPECT_GE(min_gap, 0.4 * ideal);
  EXPECT_GE(max_reach, 0.6 * kRadius);
  EXPECT_LT(max_reach, kRadius);
}

TEST(Decomposition, ConcaveThreeLobedSectionKeepsTheFibresInside) {
  // r(θ) = R (1 + 0.45 cos 3θ): three lobes with concave waists between them, where the mean
  // value image of the square's interior reaches outside the section.
  const auto lobed =
      test_data::make_cylinder(kRadius, kLength, 96, 30, false, [](double a) { return 1 + 0.45 * std::cos(3 * a); });
  const std::vector<model::Landmark> bottom = cap_area(0), top = cap_area(kLength);
  const auto set = fibres::decompose(lobed.mesh, bottom, top, {.fibres = 100, .segments = 15});
  const geometry::AabbTree tree(lobed.mesh);
  int inside = 0, interior = 0;
  double worst_length = 0;
  for (const auto& f : set.fibres) {
    for (size_t k = 1; k + 1 < f.points.size(); ++k, ++interior)
      inside += tree.side(f.points[k]) != geometry::Side::outside;
    worst_length = std::max(worst_length, std::abs(f.length_m - kLength) / kLength);
  }
  std::printf("three-lobed 100 x 15: %.2f %% of interior points inside (%zu anchored), worst length error %.2f %%\n",
              100.0 * inside / interior, set.binding.anchored_points(), 100 * worst_length);
  EXPECT_GE(double(inside) / interior, 0.995);
  EXPECT_LE(worst_length, 0.05);
}

using msk::test_data::expect_invalid;

TEST(Decomposition, RejectsBadInput) {
  const auto cylinder = test_data::make_cylinder(kRadius, kLength, 24, 40, false);
  const auto bottom = cap_area(0), top = cap_area(kLength);
  expect_invalid([&] { (void)fibres::decompose(cylinder.mesh, bottom, top, {.fibres = 0}); }, "fibre");
  expect_invalid([&] { (void)fibres::decompose(cylinder.mesh, bottom, top, {.segments = 0}); }, "");
  expect_invalid([&] { (void)fibres::decompose(cylinder.mesh, bottom, top, {.fibres = 10000000}); }, "");
  expect_invalid([&] { (void)fibres::decompose(cylinder.mesh, {}, top); }, "");
  expect_invalid([&] { (void)fibres::decompose(cylinder.mesh, bottom, bottom); }, "");
  geometry::TriangleMesh open = cylinder.mesh;
  open.triangles.conservativeResize(open.triangles.rows() - 1, 3);
  expect_invalid([&] { (void)fibres::decompose(open, bottom, top); }, "");
}

}  // namespace
