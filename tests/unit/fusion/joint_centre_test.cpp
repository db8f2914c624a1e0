// Functional hip centre of the phantom from a ±30° multi-axis hip motion.
#include <fusion/joint_centre.hpp>
#include <model/kinematics.hpp>
#include <model/phantom.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// Femur markers in the pelvis frame over a star-and-circle hip motion of ±30° (the "star arc"
// protocol of functional hip calibration), with optional uniform noise of amplitude `noise`.
msk::fusion::MarkerTrajectories femur_markers_in_pelvis(double noise, int frames = 400) {
  const auto model = msk::model::make_phantom_model();
  const auto& hip = *model.find_joint("hip_r");
  const auto& femur = *model.find_region("femur_r");
  msk::fusion::MarkerTrajectories out;
  uint64_t state = 7;
  auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return 2 * static_cast<double>(state >> 11) / static_cast<double>(1ull << 53) - 1;
  };
  for (const auto& l : femur.landmarks) {
    if (!l.motion_landmark) continue;
    std::vector<Eigen::Vector3d> traj;
    for (int f = 0; f < frames; ++f) {
      const double s = 2 * std::numbers::pi * f / frames;
      const std::vector<double> q{30 * kDeg * std::sin(s), 30 * kDeg * std::sin(2 * s + 0.5), 15 * kDeg * std::cos(s)};
      Eigen::Vector3d p = msk::model::joint_motion(hip, q) * l.position;
      for (int k = 0; k < 3; ++k) p[k] += noise * uniform();
      traj.push_back(p);
    }
    out.push_back(std::move(traj));
  }
  return out;
}

TEST(JointCentre, KirkRecoversThePhantomHipCentre) {
  const auto model = msk::model::make_phantom_model();
  const Eigen::Vector3d truth = model.find_joint("hip_r")->centre;
  const auto markers = femur_markers_in_pelvis(0.0);
  const Eigen::Vector3d start = truth + Eigen::Vector3d(0.03, -0.02, 0.04);  // 5.4 cm off
  const auto kirk = msk::fusion::fit_joint_centre_kirk(markers, start);
  EXPECT_TRUE(kirk.converged);
  EXPECT_LT((kirk.centre - truth).norm(), 1e-6) << kirk.iterations << " iterations";
  EXPECT_GT(kirk.confidence, 0.99);
  const auto sphere = msk::fusion::fit_joint_centre_sphere(markers);
  EXPECT_LT((sphere.centre - truth).norm(), 1e-9);
}

TEST(JointCentre, WithinTwoMillimetresUnderSkinMarkerNoise) {
  const auto model = msk::model::make_phantom_model();
  const Eigen::Vector3d truth = model.find_joint("hip_r")->centre;
  const auto markers = femur_markers_in_pelvis(0.002);
  const auto sphere = msk::fusion::fit_joint_centre_sphere(markers);
  const auto kirk = msk::fusion::fit_joint_centre_kirk(markers, sphere.centre);
  std::printf("2 mm noise: Kirk error %.3f mm (se %.3f mm, confidence %.2f, %d iterations), sphere %.3f mm\n",
              (kirk.centre - truth).norm() * 1e3, kirk.standard_error_m * 1e3, kirk.confidence, kirk.iterations,
              (sphere.centre - truth).norm() * 1e3);
  EXPECT_LT((kirk.centre - truth).norm(), 0.002);
  EXPECT_LT((sphere.centre - truth).norm(), 0.002);
  EXPECT_GT(kirk.confidence, 0.3);
  EXPECT_LT(kirk.standard_error_m, 0.002);
}

TEST(JointCentre, PlanarMotionHasLowConfidence) {
  // Flexion only: the centre along the flexion axis is not determined by the motion.
  const auto model = msk::model::make_phantom_model();
  const auto& hip = *model.find_joint("hip_r");
  msk::fusion::MarkerTrajectories markers;
  for (const auto& l : model.find_region("femur_r")->landmarks) {
    if (!l.motion_landmark) continue;
    std::vector<Eigen::Vector3d> traj;
    for (int f = 0; f < 100; ++f) {
      const std::vector<double> q{(f * 0.6 - 30) * kDeg, 0, 0};
      traj.push_back(msk::model::joint_motion(hip, q) * l.position + Eigen::Vector3d(1e-4 * std::sin(f), 0, 0));
    }
    markers.push_back(std::move(traj));
  }
  const auto kirk = msk::fusion::fit_joint_centre_kirk(markers, hip.centre + Eigen::Vector3d(0, 0.01, 0));
  EXPECT_LT(kirk.confidence, 0.5);
}

TEST(JointCentre, BadInputThrows) {
  msk::fusion::MarkerTrajectories none;
  EXPECT_THROW(msk::fusion::fit_joint_centre_kirk(none, Eigen::Vector3d::Zero()), std::invalid_argument);
  msk::fusion::MarkerTrajectories one{{Eigen::Vector3d::Zero()}};
  EXPECT_THROW(msk::fusion::fit_joint_centre_kirk(one, Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(msk::fusion::fit_joint_centre_sphere(one), std::invalid_argument);
}

}  // namespace
