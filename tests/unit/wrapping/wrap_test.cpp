// Wrapping against closed forms: sphere and cylinder lengths, contact points on the surface
// and tangent to it, continuity over a sweep, the string method against the sphere.
#include <wrapping/wrap.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using namespace msk::wrapping;

WrapSurface sphere(double r, Eigen::Vector3d c = Eigen::Vector3d::Zero()) {
  WrapSurface s{.shape = SurfaceShape::sphere, .radii = {r, r, r}};
  s.frame.translation = c;
  return s;
}

WrapSurface cylinder(double r, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  WrapSurface s{.shape = SurfaceShape::cylinder, .radii = {r, 0, 0}};
  s.frame.rotation = q;
  s.frame.translation = {0.01, -0.02, 0.03};
  return s;
}

double polyline_length(const std::vector<Eigen::Vector3d>& x) {
  double l = 0;
  for (size_t i = 1; i < x.size(); ++i) l += (x[i] - x[i - 1]).norm();
  return l;
}

TEST(WrapSphere, LengthIsTheGeodesicAndContactsAreTangent) {
  const auto s = sphere(0.03, {0.1, 0.2, 0.3});
  const Eigen::Vector3d p = s.frame.translation + Eigen::Vector3d(0.08, -0.01, 0.02);
  const Eigen::Vector3d q = s.frame.translation + Eigen::Vector3d(-0.07, 0.02, -0.01);
  const auto path = wrap_segment(p, q, s, {.arc_samples = 4000});
  ASSERT_TRUE(path.wrapped);
  // The polyline through 4000 arc samples converges on the geodesic length (chord error
  // ~ r θ³ / (24 n²) ≈ 1e-10 m here).
  EXPECT_NEAR(path.length, polyline_length(path.points), 1e-6 * path.length);
  const Eigen::Vector3d t1 = path.points[1], t2 = path.points[path.points.size() - 2];
  EXPECT_NEAR(s.signed_distance(t1), 0, 1e-12);
  EXPECT_NEAR(s.signed_distance(t2), 0, 1e-12);
  EXPECT_NEAR((t1 - s.frame.translation).dot(p - t1), 0, 1e-12);  // tangent at the entry
  EXPECT_NEAR((t2 - s.frame.translation).dot(q - t2), 0, 1e-12);  // and at the exit
}

TEST(WrapSphere, StraightWhenTheLineClearsTheSphere) {
  const auto s = sphere(0.02);
  const auto path = wrap_segment({0.05, 0.03, 0}, {-0.05, 0.03, 0}, s);
  EXPECT_FALSE(path.wrapped);
  EXPECT_NEAR(path.length, 0.1, 1e-15);
}

TEST(WrapCylinder, GoldenSectionHeightsGiveTheUnrolledLength) {
  const auto s = cylinder(0.025, Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized())));
  for (const double dz : {0.0, 0.03, -0.08, 0.2}) {
    const Eigen::Vector3d p = s.frame * Eigen::Vector3d(0.06, -0.01, 0.0);
    const Eigen::Vector3d q = s.frame * Eigen::Vector3d(-0.05, 0.015, dz);
    const auto path = wrap_segment(p, q, s);
    ASSERT_TRUE(path.wrapped);
    const int side = path.winding.dot(s.frame.rotation * Eigen::Vector3d::UnitZ()) > 0 ? 1 : -1;
    const double exact = cylinder_path_length(p, q, s, side);
    EXPECT_NEAR(path.length, exact, 1e-6 * exact) << "dz " << dz;
    // The shorter side was chosen.
    EXPECT_LE(exact, cylinder_path_length(p, q, s, -side) + 1e-15);
    EXPECT_NEAR(s.signed_distance(path.points[1]), 0, 1e-12);
    EXPECT_NEAR(s.signed_distance(path.points[path.points.size() - 2]), 0, 1e-12);
  }
}

TEST(WrapCylinder, KeepsItsSideOverASweepUntilTheLineClears) {
  // Q sweeps across behind the cylinder: the short side changes half-way, the path does not.
  const auto s = cylinder(0.02);
  const Eigen::Vector3d p = s.frame * Eigen::Vector3d(0.08, 0, 0);
  std::optional<Eigen::Vector3d> winding;
  double last = 0;
  int flips = 0;
  for (int k = 0; k <= 100; ++k) {
    const double y = -0.015 + 0.0003 * k;
    const Eigen::Vector3d q = s.frame * Eigen::Vector3d(-0.08, y, 0.01);
    const auto path = wrap_segment(p, q, s, {.previous_winding = winding});
    ASSERT_TRUE(path.wrapped);
    if (winding && winding->dot(path.winding) < 0) ++flips;
    if (k > 0) {
      EXPECT_LT(std::abs(path.length - last), 1e-3) << "jump at step " << k;
    }
    winding = path.winding;
    last = path.length;
  }
  EXPECT_EQ(flips, 0);
}

TEST(WrapString, EllipsoidWithEqualAxesMatchesTheSphere) {
  auto e = sphere(0.03);
  e.shape = SurfaceShape::ellipsoid;
  const Eigen::Vector3d p(0.08, -0.01, 0.02), q(-0.07, 0.02, -0.01);
  const auto numeric = wrap_segment(p, q, e);
  const auto exact = wrap_segment(p, q, sphere(0.03));
  ASSERT_TRUE(numeric.wrapped);
  // 65 string points: the chord error of the contact arc is below 1e-4 relative.
  EXPECT_NEAR(numeric.length, exact.length, 1e-4 * exact.length);
  EXPECT_GT(numeric.winding.dot(exact.winding), 0.99);
  for (const auto& x : numeric.points) EXPECT_GT(e.signed_distance(x), -1e-9);
}

TEST(WrapString, CappedCylinderOverTheCapIsShorterThanAroundTheSide) {
  WrapSurface c{.shape = SurfaceShape::capped_cylinder, .radii = {0.02, 0, 0.03}};
  // Endpoints beyond the cap, on either side of the axis: the path crosses the cap sphere.
  const Eigen::Vector3d p(0.05, 0, 0.045), q(-0.05, 0, 0.045);
  const auto path = wrap_segment(p, q, c);
  ASSERT_TRUE(path.wrapped);
  const auto cap = wrap_segment(p, q, sphere(0.02, {0, 0, 0.03}));
  EXPECT_NEAR(path.length, cap.length, 2e-4 * cap.length);
}

TEST(Wrap, BadInputIsRefused) {
  const auto s = sphere(0.03);
  const auto inside = wrap_segment({0.01, 0, 0}, {0.1, 0, 0}, s);
  EXPECT_TRUE(inside.endpoint_inside);
  EXPECT_FALSE(inside.wrapped);
  EXPECT_THROW(wrap_segment({std::nan(""), 0, 0}, {0.1, 0, 0}, s), std::invalid_argument);
  msk::model::Obstacle zero{.name = "head", .shape = msk::model::ObstacleShape::sphere};
  EXPECT_THROW(WrapSurface::from_obstacle(zero, {}), std::invalid_argument);
  zero.radii = {0.02, 0, 0};
  EXPECT_NO_THROW(WrapSurface::from_obstacle(zero, {}));
}

TEST(GoldenSection, FindsTheMinimumOfAParabola) {
  int n = 0;
  const double x = golden_section_minimum([](double t) { return (t - 0.3) * (t - 0.3); }, -1, 2, 1e-12, &n);
  EXPECT_NEAR(x, 0.3, 1e-10);
  EXPECT_GT(n, 40);
}

}  // namespace
