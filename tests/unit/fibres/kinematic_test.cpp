// Two-bone blending: the weight's end values and seed 001's parameters, fibres at rest, a
// common rigid motion, the ends following their bones, and bad parameters.
#include <fibres/kinematic.hpp>

#include <gtest/gtest.h>

#include "support/expect_invalid.hpp"

#include <Eigen/Geometry>

namespace {

using namespace msk;

fibres::FibreFrame straight_fibres(int n, int m) {
  fibres::FibreFrame f{.fibres = n, .segments = m};
  f.points.resize(3, n * (m + 1));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k <= m; ++k) f.point(i, k) = Eigen::Vector3d(0.01 * i, 0, 0.2 * k / m);
  fibres::measure_lengths(f);
  return f;
}

model::Pose pose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  return {Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())), t};
}

TEST(Kinematic, WeightRunsFromOriginToInsertion) {
  for (const double a : {-1.0, -0.042, 0.0, 0.5, 1.0}) {
    EXPECT_DOUBLE_EQ(fibres::blending_weight(0, a), 1.0);
    EXPECT_NEAR(fibres::blending_weight(1, a), 0.0, 1e-15);
    for (double t = 0; t <= 1; t += 0.05) {
      EXPECT_GE(fibres::blending_weight(t, a), -1e-15);
      EXPECT_LE(fibres::blending_weight(t, a), 1 + 1e-15);
    }
  }
  EXPECT_DOUBLE_EQ(fibres::blending_weight(0.5, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(fibres::seed_blending_parameter("psoas_r"), -0.042);
  EXPECT_DOUBLE_EQ(fibres::seed_blending_parameter("iliacus_r"), -0.024);
  EXPECT_DOUBLE_EQ(fibres::seed_blending_parameter("gluteus_maximus_r"), -0.042);
  EXPECT_DOUBLE_EQ(fibres::seed_blending_parameter("gluteus_medius_r"), 0.0);
  EXPECT_DOUBLE_EQ(fibres::seed_blending_parameter("spindle"), 0.0);
}

TEST(Kinematic, IdentityAndCommonRigidMotion) {
  const auto rest = straight_fibres(5, 10);
  const fibres::KinematicFibres blend(rest, -0.042);
  fibres::FibreFrame out;
  blend.evaluate({}, {}, out);
  EXPECT_EQ((out.points - rest.points).cwiseAbs().maxCoeff(), 0.0);
  const auto m = pose(0.8, {1, 1, 0}, {0.1, 0.2, -0.3});
  blend.evaluate(m, m, out);
  for (int f = 0; f < 5; ++f) {
    EXPECT_NEAR(out.lengths[size_t(f)], rest.lengths[size_t(f)], 1e-12);
    for (int k = 0; k <= 10; ++k) EXPECT_LT((out.point(f, k) - m * Eigen::Vector3d(rest.point(f, k))).norm(), 1e-12);
  }
}

TEST(Kinematic, EndsFollowTheirBonesAndTheMiddleBlends) {
  const auto rest = straight_fibres(3, 4);
  const fibres::KinematicFibres blend(rest, 0.0);
  const auto origin = pose(0, {0, 0, 1}, {0, 0, 0});
  const auto insertion = pose(0, {0, 0, 1}, {0.04, 0, 0});
  fibres::FibreFrame out;
  blend.evaluate(origin, insertion, out);
  for (int f = 0; f < 3; ++f) {
    EXPECT_LT((out.point(f, 0) - Eigen::Vector3d(rest.point(f, 0))).norm(), 1e-15);
    EXPECT_LT((out.point(f, 4) - (Eigen::Vector3d(rest.point(f, 4)) + insertion.translation)).norm(), 1e-15);
    // a = 0: the blend is linear in t, so point k moves by t · 4 cm.
    EXPECT_NEAR(out.point(f, 2).x() - rest.point(f, 2).x(), 0.02, 1e-15);
  }
}

TEST(Kinematic, RejectsBadInput) {
  test_data::expect_invalid([] { (void)fibres::blending_weight(0.5, 1.5); }, "outside");
  test_data::expect_invalid([] { (void)fibres::KinematicFibres(straight_fibres(2, 3), 2.0); }, "");
  test_data::expect_invalid([] { (void)fibres::KinematicFibres(fibres::FibreFrame{}, 0.0); }, "empty");
  auto broken = straight_fibres(2, 3);
  broken.segments = 4;
  test_data::expect_invalid([&] { (void)fibres::KinematicFibres(broken, 0.0); }, "points");
}

}  // namespace
