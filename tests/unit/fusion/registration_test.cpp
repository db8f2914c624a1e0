// Registration on the phantom with ground truth: exact markers, then noise, gaps and swaps.
#include <fusion/registration.hpp>
#include <model/phantom.hpp>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <numbers>

namespace {

using msk::fusion::FrameRegistrar;
using msk::fusion::PoseQuality;

double angle_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::AngleAxisd(a.conjugate() * b).angle() * 180 / std::numbers::pi;
}

struct Frame {
  std::vector<Eigen::Vector3d> positions;
  std::vector<uint8_t> valid;
};

Frame frame_of(const msk::model::PhantomTrial& t, size_t f) {
  Frame fr{t.positions[f], {}};
  for (bool v : t.valid[f]) fr.valid.push_back(v ? 1 : 0);
  return fr;
}

// Error of an estimated motion against the truth, measured at the region's marker centroid
// (where the translation of a rigid fit is best determined) and as a rotation angle.
struct PoseError {
  double position_m, angle_deg;
};
PoseError pose_error(const msk::model::Pose& est, const msk::model::Pose& truth, const Eigen::Vector3d& at) {
  return {(est * at - truth * at).norm(), angle_deg(est.rotation, truth.rotation)};
}

class PhantomRegistration : public ::testing::Test {
 protected:
  msk::model::PatientModel model = msk::model::make_phantom_model();
  msk::fusion::MarkerModel markers;
  void SetUp() override {
    const auto t = msk::model::make_phantom_trial(model, {.frames = 1});
    markers = msk::fusion::make_marker_model(model, t.marker_names);
  }
  Eigen::Vector3d centroid(size_t region) const {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& m : markers.regions[region].markers) c += m.rest_position;
    return c / static_cast<double>(markers.regions[region].markers.size());
  }
};

TEST_F(PhantomRegistration, ExactMarkersGiveTheTruePoses) {
  const auto trial = msk::model::make_phantom_trial(model);
  FrameRegistrar reg(model, markers, trial.marker_names);
  double worst_mm = 0, worst_deg = 0;
  for (size_t f = 0; f < trial.positions.size(); ++f) {
    const Frame fr = frame_of(trial, f);
    const auto& est = reg.solve(fr.positions, fr.valid);
    ASSERT_EQ(est.size(), 2u);
    for (size_t r = 0; r < 2; ++r) {
      EXPECT_EQ(est[r].quality, PoseQuality::good) << "frame " << f << " region " << r;
      EXPECT_EQ(est[r].markers_used, 4u);
      const PoseError e = pose_error(est[r].motion, trial.region_motion[f][r], centroid(r));
      worst_mm = std::max(worst_mm, e.position_m * 1e3);
      worst_deg = std::max(worst_deg, e.angle_deg);
    }
  }
  EXPECT_LE(worst_mm, 0.01);
  EXPECT_LE(worst_deg, 0.01);
  std::printf("exact markers: worst %.2e mm, %.2e deg over %zu frames\n", worst_mm, worst_deg, trial.positions.size());
}

// Bounds derived from the fit's statistics: with independent noise of standard deviation s
// per coordinate (the phantom's noise is uniform in [-a, a]: s = a / sqrt 3) on n markers,
// the translation at the marker centroid has standard deviation s / sqrt(n) per axis and
// the rotation about a principal axis s / sqrt(I), I the marker "inertia" about that axis
// (the smallest eigenvalue of sum |r|^2 1 - r r^T bounds it). The test allows 5 sigma
// (3D: sqrt 3 of the per-axis figure) computed from the markers actually used in that frame.
struct Bound {
  double position_m, angle_rad;
};
Bound derived_bound(const std::vector<Eigen::Vector3d>& used, double s) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : used) c += p;
  c /= static_cast<double>(used.size());
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (const auto& p : used) {
    const Eigen::Vector3d r = p - c;
    inertia += r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
  }
  const double i_min = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues()(0);
  const double n = static_cast<double>(used.size());
  return {5 * std::sqrt(3.0) * s / std::sqrt(n), 5 * std::sqrt(3.0) * s / std::sqrt(i_min)};
}

TEST_F(PhantomRegistration, NoiseGapsAndASwappedMarkerStayWithinTheDerivedBounds) {
  const double a = 0.002;
  auto trial = msk::model::make_phantom_trial(model, {.marker_noise_m = a});
  // 20 % random gaps (deterministic generator), and RASI swapped with RTHU in frames 50..99.
  uint64_t state = 12345;
  auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / static_cast<double>(1ull << 53);
  };
  size_t gaps = 0, total = 0;
  for (auto& v : trial.valid) {
    for (size_t m = 0; m < v.size(); ++m, ++total) {
      if (uniform() < 0.2) v[m] = false, ++gaps;
    }
  }
  const size_t rasi = 0, rthu = 4;
  for (size_t f = 50; f < 100; ++f) std::swap(trial.positions[f][rasi], trial.positions[f][rthu]);
  for (size_t f = 50; f < 100; ++f) trial.valid[f][rasi] = trial.valid[f][rthu] = true;

  FrameRegistrar reg(model, markers, trial.marker_names);
  const double s = a / std::sqrt(3.0);
  int unsolved = 0, degraded = 0, checked = 0;
  for (size_t f = 0; f < trial.positions.size(); ++f) {
    const Frame fr = frame_of(trial, f);
    const auto& est = reg.solve(fr.positions, fr.valid);
    for (size_t r = 0; r < 2; ++r) {
      const auto& e = est[r];
      ASSERT_TRUE(e.motion.translation.allFinite() && e.motion.rotation.coeffs().allFinite()) << "NaN pose, frame " << f;
      ASSERT_TRUE(std::isfinite(e.residual_rms));
      if (e.quality == PoseQuality::unsolved) {
        ++unsolved;
        continue;
      }
      if (e.quality == PoseQuality::degraded) ++degraded;
      // The swapped markers must have been rejected, never used.
      if (f >= 50 && f < 100) {
        EXPECT_GE(e.markers_rejected, 1u) << "frame " << f << " region " << r;
      }
      std::vector<Eigen::Vector3d> used;
      for (size_t k = 0; k < markers.regions[r].markers.size(); ++k) {
        const size_t idx = r * 4 + k;
        if (fr.valid[idx] && !(f >= 50 && f < 100 && (idx == rasi || idx == rthu)))
          used.push_back(markers.regions[r].markers[k].rest_position);
      }
      if (e.used_joint_centre) used.push_back(model.joints[0].centre);
      ASSERT_GE(used.size(), 3u);
      const Bound b = derived_bound(used, s);
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (const auto& p : used) c += p;
      c /= static_cast<double>(used.size());
      const PoseError err = pose_error(e.motion, trial.region_motion[f][r], c);
      // A child solved with its joint centre inherits the parent's error at that point.
      const double slack = e.used_joint_centre ? 2.0 : 1.0;
      EXPECT_LE(err.position_m, slack * b.position_m) << "frame " << f << " region " << r;
      EXPECT_LE(err.angle_deg, slack * b.angle_rad * 180 / std::numbers::pi) << "frame " << f << " region " << r;
      ++checked;
    }
  }
  std::printf("noise %.1f mm, %zu/%zu gaps, swap in 50 frames: %d region-frames checked, %d degraded, %d unsolved\n",
              a * 1e3, gaps, total, checked, degraded, unsolved);
  EXPECT_GT(checked, 350);
  EXPECT_GT(degraded, 50);
}

TEST_F(PhantomRegistration, ASwapWithinTheFemurAndAGhostAreRejected) {
  auto trial = msk::model::make_phantom_trial(model, {.frames = 60});
  // RTHU and RTHD (both on the femur) swap labels; RPSI becomes a ghost 8 cm away.
  for (size_t f = 0; f < 60; ++f) {
    std::swap(trial.positions[f][4], trial.positions[f][5]);
    trial.positions[f][2] += Eigen::Vector3d(0.05, -0.04, 0.05);
  }
  FrameRegistrar reg(model, markers, trial.marker_names);
  for (size_t f = 0; f < 60; ++f) {
    const Frame fr = frame_of(trial, f);
    const auto& est = reg.solve(fr.positions, fr.valid);
    // Pelvis: three good markers outvote the ghost.
    EXPECT_EQ(est[0].quality, PoseQuality::degraded);
    EXPECT_EQ(est[0].markers_rejected, 1u);
    EXPECT_LT(pose_error(est[0].motion, trial.region_motion[f][0], centroid(0)).position_m, 1e-9);
    // Femur: two of four markers are wrong; the condyles and the hip centre placed by the
    // pelvis agree, so the swapped pair is rejected.
    EXPECT_EQ(est[1].quality, PoseQuality::degraded) << "frame " << f;
    EXPECT_EQ(est[1].markers_rejected, 2u) << "frame " << f;
    EXPECT_TRUE(est[1].used_joint_centre);
    EXPECT_LT(pose_error(est[1].motion, trial.region_motion[f][1], centroid(1)).position_m, 1e-9) << "frame " << f;
  }
}

TEST_F(PhantomRegistration, TooFewMarkersAreFlaggedAndTheRegionFollowsItsParent) {
  auto trial = msk::model::make_phantom_trial(model, {.frames = 3});
  FrameRegistrar reg(model, markers, trial.marker_names, {.joint_centre_fallback = false});
  Frame fr = frame_of(trial, 0);
  reg.solve(fr.positions, fr.valid);
  fr = frame_of(trial, 1);
  for (size_t m = 4; m < 7; ++m) fr.valid[m] = 0;  // femur keeps one marker
  fr.positions[5] = Eigen::Vector3d::Constant(std::nan(""));
  const auto& est = reg.solve(fr.positions, fr.valid);
  EXPECT_EQ(est[0].quality, PoseQuality::good);
  EXPECT_EQ(est[1].quality, PoseQuality::unsolved);
  EXPECT_TRUE(est[1].motion.translation.allFinite());
  // Held relative to the pelvis: the femur moved with it from frame 0.
  const auto expected = trial.region_motion[1][0] * trial.region_motion[0][0].inverse() * trial.region_motion[0][1];
  EXPECT_LT((est[1].motion * Eigen::Vector3d::Zero() - expected * Eigen::Vector3d::Zero()).norm(), 1e-9);
}

TEST_F(PhantomRegistration, TwoMarkersAndTheJointCentreSolveTheFemur) {
  const auto trial = msk::model::make_phantom_trial(model, {.frames = 2});
  FrameRegistrar reg(model, markers, trial.marker_names);
  Frame fr = frame_of(trial, 1);
  fr.valid[4] = fr.valid[5] = 0;  // thigh markers gone: condyles + hip centre remain
  const auto& est = reg.solve(fr.positions, fr.valid);
  EXPECT_EQ(est[1].quality, PoseQuality::degraded);
  EXPECT_TRUE(est[1].used_joint_centre);
  EXPECT_EQ(est[1].markers_used, 2u);
  EXPECT_LT(pose_error(est[1].motion, trial.region_motion[1][1], centroid(1)).position_m, 1e-9);
}

TEST(Registration, RejectsAFrameOfTheWrongSize) {
  const auto model = msk::model::make_phantom_model();
  const auto trial = msk::model::make_phantom_trial(model, {.frames = 1});
  const auto markers = msk::fusion::make_marker_model(model, trial.marker_names);
  FrameRegistrar reg(model, markers, trial.marker_names);
  std::vector<Eigen::Vector3d> p(3);
  std::vector<uint8_t> v(3);
  EXPECT_THROW(reg.solve(p, v), std::invalid_argument);
  const std::vector<std::string> other{"RASI"};
  EXPECT_THROW(FrameRegistrar(model, markers, other), std::invalid_argument);
}

}  // namespace
