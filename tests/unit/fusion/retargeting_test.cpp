// Kalman retargeting of the phantom walk from a tall to a short skeleton.
#include <fusion/gait_phantom.hpp>
#include <fusion/retargeting.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace {

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

msk::fusion::RetargetingConstraints short_constraints(const msk::fusion::GaitPhantomOptions& o, double scale) {
  msk::fusion::RetargetingConstraints c{.segment_lengths = msk::fusion::scaled_gait_lengths(o, scale)};
  // The ankles (0.08 m above the floor in stance). Not the toes as well: the short foot cannot
  // span the tall foot's heel-to-toe footprint, so one point per foot is constrained.
  for (const int p : {3, 7}) c.feet.push_back({.point = p, .contact_height_m = 0.09, .contact_speed_m_s = 0.05});
  return c;
}

TEST(Retargeting, TallToShortKeepsTheFootprintsAndTheJointAngleCurves) {
  const msk::fusion::GaitPhantomOptions o{.frames = 400};
  const auto tall = msk::fusion::make_gait_phantom(o);
  const double scale = 0.8;
  msk::fusion::MotionRetargeter filter(tall.skeleton, short_constraints(o, scale));
  std::array<std::vector<double>, 4> src_angles, dst_angles;
  double worst_length = 0, worst_footprint = 0;
  int contact_frames = 0;
  for (size_t f = 0; f < tall.points.size(); ++f) {
    const auto& out = filter.step(tall.points[f], 1 / o.rate_hz);
    worst_length = std::max(worst_length, out.max_length_error_m);
    const auto a = msk::fusion::gait_angles(tall.points[f]), b = msk::fusion::gait_angles(out.points);
    for (size_t k = 0; k < 4; ++k) src_angles[k].push_back(a[k]), dst_angles[k].push_back(b[k]);
    // Footprints: while the tall subject's foot is planted, the short one's is at the same
    // place on the floor (horizontal distance). The touch-down frame itself is skipped: a
    // causal filter sees the foot stop one frame later (its speed is taken from the frame
    // before).
    for (int side = 0; side < 2; ++side) {
      const auto s = static_cast<size_t>(side);
      if (f == 0 || !tall.stance[f][s] || !tall.stance[f - 1][s]) continue;
      const size_t ankle = side == 0 ? 3 : 7;
      const Eigen::Vector3d d = out.points[ankle] - tall.points[f][ankle];
      worst_footprint = std::max(worst_footprint, std::hypot(d.x(), d.y()));
      ++contact_frames;
    }
  }
  double worst_r = 1;
  for (size_t k = 0; k < 4; ++k) worst_r = std::min(worst_r, correlation(src_angles[k], dst_angles[k]));
  std::printf("tall -> short (x%.1f): footprint error max %.2f mm over %d stance frames, length error max %.3f mm, "
              "joint-angle correlation min %.4f\n",
              scale, worst_footprint * 1e3, contact_frames, worst_length * 1e3, worst_r);
  EXPECT_LT(worst_footprint, 0.01);
  EXPECT_LT(worst_length, 0.001);
  EXPECT_GE(worst_r, 0.95);
}

TEST(Retargeting, AShorterStepIsTakenWhenTheConstraintChangesMidStream) {
  const msk::fusion::GaitPhantomOptions o{.frames = 400};
  const auto tall = msk::fusion::make_gait_phantom(o);
  auto c = short_constraints(o, 0.8);
  msk::fusion::MotionRetargeter filter(tall.skeleton, c);
  for (size_t f = 0; f < 200; ++f) filter.step(tall.points[f], 1 / o.rate_hz);
  c.step_length_scale = 0.8;
  filter.set_constraints(c);
  double last_x = 0, tall_x = 0;
  for (size_t f = 200; f < tall.points.size(); ++f) {
    const auto& out = filter.step(tall.points[f], 1 / o.rate_hz);
    last_x = out.points[0].x();
    tall_x = tall.points[f][0].x();
  }
  // Shorter steps: the short skeleton ends behind the tall one.
  EXPECT_LT(last_x, tall_x - 0.1);
}

TEST(Retargeting, BadConstraintsAndFramesThrow) {
  const auto tall = msk::fusion::make_gait_phantom({.frames = 2});
  EXPECT_THROW(msk::fusion::MotionRetargeter(tall.skeleton, {}), std::invalid_argument);
  auto c = short_constraints({}, 1.0);
  c.segment_lengths[2] = -1;
  EXPECT_THROW(msk::fusion::MotionRetargeter(tall.skeleton, c), std::invalid_argument);
  msk::fusion::MotionRetargeter filter(tall.skeleton, short_constraints({}, 1.0));
  std::vector<Eigen::Vector3d> bad = tall.points[0];
  bad[3].x() = std::nan("");
  EXPECT_THROW(filter.step(bad, 0.01), std::invalid_argument);
  EXPECT_THROW(filter.step(std::vector<Eigen::Vector3d>(3), 0.01), std::invalid_argument);
}

}  // namespace
