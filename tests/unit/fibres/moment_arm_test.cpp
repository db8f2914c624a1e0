// Tendon excursion: polynomial fits, the moment arm of a length known in closed form, and OpenSim's
// sign.
#include <fibres/moment_arm.hpp>

#include <gtest/gtest.h>

#include "support/expect_invalid.hpp"

#include <cmath>
#include <numbers>

namespace {

using namespace msk;

TEST(MomentArm, FitReproducesAQuarticOffCentre) {
  std::vector<double> x, y;
  for (int i = 0; i <= 35; ++i) {
    x.push_back(-0.17 + 0.035 * i);
    const double v = x.back();
    y.push_back(0.3 - 0.02 * v + 0.5 * v * v - 0.1 * v * v * v + 0.04 * v * v * v * v);
  }
  const auto p = fibres::fit_polynomial(x, y, 4);
  ASSERT_EQ(p.coefficients.size(), 5);
  EXPECT_NEAR(p.coefficients(0), 0.3, 1e-10);
  EXPECT_NEAR(p.coefficients(1), -0.02, 1e-10);
  EXPECT_NEAR(p.coefficients(4), 0.04, 1e-9);
  EXPECT_NEAR(p.derivative()(0.5), -0.02 + 0.5 - 0.3 * 0.25 + 0.16 * 0.125, 1e-9);
}

TEST(MomentArm, PulleyOfKnownRadiusHasThatMomentArm) {
  // A muscle wound on a pulley of radius 3 cm shortens by r dθ as θ grows: r = −dl/dθ = +0.03 m.
  // A string from a point at distance d from the joint to a point at distance e has
  // l = sqrt(d² + e² − 2de cos θ); its moment arm is −de sin θ / l.
  std::vector<double> angles, pulley, string;
  const double d = 0.1, e = 0.05;
  for (int deg = -10; deg <= 60; deg += 2) {
    const double th = deg * std::numbers::pi / 180;
    angles.push_back(th);
    pulley.push_back(0.25 - 0.03 * th);
    string.push_back(std::sqrt(d * d + e * e - 2 * d * e * std::cos(th + 1.0)));
  }
  const auto r_pulley = fibres::moment_arms(angles, pulley);
  const auto r_string = fibres::moment_arms(angles, string);
  for (size_t i = 0; i < angles.size(); ++i) {
    EXPECT_NEAR(r_pulley[i], 0.03, 1e-12);
    const double th = angles[i] + 1.0;
    const double exact = -d * e * std::sin(th) / std::sqrt(d * d + e * e - 2 * d * e * std::cos(th));
    // 5e-4 m: the quartic's fit error, 1 % of the arm.
    EXPECT_NEAR(r_string[i], exact, 5e-4) << "at " << angles[i] << " rad";
  }
}

TEST(MomentArm, RejectsBadInput) {
  test_data::expect_invalid([] { (void)fibres::fit_polynomial({1, 2}, {1}, 1); }, "values");
  test_data::expect_invalid([] { (void)fibres::moment_arms({1, 1, 2, 2, 3}, {1, 2, 3, 4, 5}); }, "distinct");
  test_data::expect_invalid([] { (void)fibres::moment_arms({0, 1, 2, 3, NAN}, {1, 2, 3, 4, 5}); }, "finite");
  test_data::expect_invalid([] { (void)fibres::fit_polynomial({0, 1}, {0, 1}, 11); }, "degree");
}

}  // namespace
