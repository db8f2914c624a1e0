// Fusion on the real data: the gait2392 subject's walk on its own OpenSim model, and the
// Vicon walk on the LHDL model scaled to it (pelvis from ASIS/PSIS, femur from its thigh
// cluster after calibration). Per-region residuals, the functional hip centre against the
// model's, and the hip angles over the trial written to an OpenSim .mot and read back.
// Fails (never skips) when the data are missing.
#include <atlas/manifest.hpp>
#include <atlas/osim_patient.hpp>
#include <fusion/engine.hpp>
#include <io/c3d.hpp>
#include <io/mot.hpp>
#include <io/trc.hpp>
#include <scaling/patient_landmarks.hpp>
#include <scaling/scaling.hpp>

#include <gtest/gtest.h>

#include "support/data_root.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>

namespace {

using namespace msk;
namespace fs = std::filesystem;

using msk::test_data::data_root;

// Per-region figures over a trial.
struct RegionFigures {
  int frames = 0, solved = 0, good = 0;
  double residual_sum = 0, residual_max = 0;
};

struct RunResult {
  std::vector<RegionFigures> regions;
  io::CoordinateTrial hip;  ///< the hip joint's coordinates per frame
};

// Runs every frame of `trial` through `engine`; collects region figures and the coordinates of `joint`.
RunResult run(fusion::FusionEngine& engine, const io::MarkerTrial& trial, const std::string& joint) {
  RunResult out;
  out.regions.resize(engine.model().regions.size());
  std::vector<Eigen::Vector3d> p(trial.marker_names.size());
  std::vector<uint8_t> v(trial.marker_names.size());
  std::vector<std::vector<double>> rows;
  for (Eigen::Index f = 0; f < trial.frame_count(); ++f) {
    for (size_t m = 0; m < p.size(); ++m) {
      v[m] = trial.is_valid(f, static_cast<Eigen::Index>(m)) ? 1 : 0;
      p[m] = v[m] ? trial.position(f, static_cast<Eigen::Index>(m)) : Eigen::Vector3d::Zero();
    }
    const auto& fr = engine.process(static_cast<uint64_t>(f), p, v);
    for (size_t r = 0; r < fr.regions.size(); ++r) {
      auto& g = out.regions[r];
      const auto& e = fr.regions[r];
      EXPECT_TRUE(e.motion.translation.allFinite() && e.motion.rotation.coeffs().allFinite());
      ++g.frames;
      if (e.quality == fusion::PoseQuality::unsolved) continue;
      ++g.solved;
      g.good += e.quality == fusion::PoseQuality::good ? 1 : 0;
      g.residual_sum += e.residual_rms;
      g.residual_max = std::max(g.residual_max, e.residual_rms);
    }
    for (const auto& j : fr.joints)
      if (j.joint == joint) rows.push_back(j.coordinates);
  }
  const auto* jd = engine.model().find_joint(joint);
  for (const auto& c : jd->coordinates) out.hip.names.push_back(c.name);
  out.hip.values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(out.hip.names.size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    out.hip.times_s.push_back(trial.times_s[r]);
    for (size_t c = 0; c < rows[r].size(); ++c) out.hip.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  }
  out.hip.translational.assign(out.hip.names.size(), 0);
  return out;
}

void print_regions(const char* what, const model::PatientModel& m, const RunResult& r) {
  for (size_t i = 0; i < r.regions.size(); ++i) {
    const auto& g = r.regions[i];
    std::printf("%s %-10s solved %4d/%4d (good %4d), residual RMS mean %.2f mm, max %.2f mm\n", what,
                m.regions[i].name.c_str(), g.solved, g.frames, g.good,
                g.solved ? g.residual_sum / g.solved * 1e3 : 0.0, g.residual_max * 1e3);
  }
}

// Writes the hip angles to a .mot, reads it back and returns the flexion range (degrees).
std::pair<double, double> mot_round_trip(const io::CoordinateTrial& hip, const std::string& name) {
  const fs::path path = fs::temp_directory_path() / name;
  io::write_mot(path, hip, {.in_degrees = true});
  const auto back = io::read_mot(path);
  EXPECT_EQ(back.row_count(), hip.row_count());
  EXPECT_EQ(back.names, hip.names);
  EXPECT_TRUE(back.values.allFinite());
  EXPECT_LT((back.values - hip.values).cwiseAbs().maxCoeff(), 1e-9);
  const double deg = 180 / std::numbers::pi;
  return {back.values.col(0).minCoeff() * deg, back.values.col(0).maxCoeff() * deg};
}

TEST(FusionRealData, Gait2392WalkOnItsOpenSimModel) {
  const fs::path dir = data_root() / "gait2392-subject01";
  const auto model = atlas::patient_model_from_osim(dir / "subject01_simbody.osim");
  const auto trial = io::read_trc(dir / "subject01_walk1.trc").trial;
  fusion::FusionEngine engine(model, trial.marker_names, trial.frame_rate_hz,
                              {.functional_window_frames = static_cast<int>(trial.frame_count())});
  const auto r = run(engine, trial, "hip_r");
  print_regions("gait2392", model, r);
  // The torso is left out: its head and shoulder markers move relative to each other in the
  // walk by more than the outlier threshold (15 mm), so it is mostly flagged unsolved. Talus
  // and toes carry no markers and follow their parents, flagged unsolved.
  for (const char* body : {"pelvis", "femur_r", "tibia_r", "calcn_r", "femur_l", "tibia_l", "calcn_l"}) {
    const auto& g = r.regions[static_cast<size_t>(std::find_if(model.regions.begin(), model.regions.end(),
                                                               [&](const auto& x) { return x.name == body; }) -
                                                  model.regions.begin())];
    EXPECT_EQ(g.solved, g.frames) << body;
    EXPECT_LT(g.residual_sum / g.solved, 0.02) << body;
  }
  const auto [lo, hi] = mot_round_trip(r.hip, "msk_gait2392_hip_r.mot");
  std::printf("gait2392 hip_flexion_r over the walk: %.1f .. %.1f deg\n", lo, hi);
  EXPECT_GT(hi - lo, 25);
  EXPECT_GT(lo, -40);
  EXPECT_LT(hi, 60);
  // Functional hip centre (pelvis frame) against the model's.
  size_t hip = 0;
  while (model.joints[hip].name != "hip_r") ++hip;
  const auto& est = engine.functional_centres()[hip];
  ASSERT_TRUE(est.has_value());
  const auto& sph = engine.functional_sphere_centres()[hip];
  const Eigen::Vector3d off = est->centre - model.joints[hip].centre;
  std::printf("gait2392 functional hip_r centre (Kirk): %.1f mm from the model's (x %.1f, y %.1f, z %.1f mm; "
              "standard error %.1f mm, conditioning %.3f, confidence %.2f); sphere fit %.1f mm\n",
              off.norm() * 1e3, off.x() * 1e3, off.y() * 1e3, off.z() * 1e3, est->standard_error_m * 1e3,
              est->conditioning, est->confidence, (sph->centre - model.joints[hip].centre).norm() * 1e3);
  // A walk moves the hip mostly in flexion: the estimate must say it is poorly determined,
  // and the model's centre stays in use.
  EXPECT_LT(est->confidence, 0.5);
  EXPECT_TRUE(est->centre.allFinite());
}

TEST(FusionRealData, ViconWalkOnTheScaledLhdlModel) {
  const auto atlas_model =
      atlas::resolve_manifest(fs::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_hip.textproto", {.data_root = data_root()});
  const auto trial = io::read_c3d(data_root() / "vicon-walking" / "walking_1.c3d").trial;
  const auto mapping = scaling::read_marker_mapping(fs::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_vicon_walking_mapping.csv");
  auto patient = scaling::landmarks_from_static_trial(trial, mapping, {.first_frame = 0, .frame_count = 10});
  auto at = [&](const char* n) { return patient.find(n)->position; };
  patient.landmarks.push_back(
      {.name = "HJC",
       .position = scaling::regression_hip_centre(at("R_ASIS"), at("L_ASIS"), at("R_PSIS"), at("L_PSIS"), true),
       .kind = scaling::LandmarkKind::derived});
  const auto scaled = scaling::scale_model(atlas_model, patient, {.method = scaling::Method::thin_plate_spline}).model;

  fusion::FusionOptions o{.functional_window_frames = static_cast<int>(trial.frame_count()) - 20};
  for (const auto& m : mapping) o.markers.assignments.push_back({m.marker, m.landmark, m.weight, m.skin_offset_m});
  o.calibration.clusters["femur_r"] = {"RTHU", "RTHD", "RTHL", "RTHC"};
  o.calibration.frame_count = 20;
  fusion::FusionEngine engine(scaled, trial.marker_names, trial.frame_rate_hz, o);
  const auto r = run(engine, trial, "hip_r");
  print_regions("walking_1", scaled, r);
  ASSERT_TRUE(engine.calibration().has_value());
  for (const auto& c : engine.calibration()->regions) {
    std::printf("calibration %s: %d frames, anatomical rms %.1f mm, joint centre used %d, cluster spread", c.region.c_str(),
                c.frames_used, c.anatomical_rms * 1e3, c.used_joint_centre ? 1 : 0);
    for (double s : c.spread_m) std::printf(" %.1f", s * 1e3);
    std::printf(" mm\n");
    EXPECT_EQ(c.frames_used, 20);
    for (double s : c.spread_m) EXPECT_LT(s, 0.01);
  }
  for (const auto& g : r.regions) {
    EXPECT_GT(g.solved, g.frames * 95 / 100);
    EXPECT_LT(g.residual_sum / g.solved, 0.03);
  }
  const auto [lo, hi] = mot_round_trip(r.hip, "msk_walking_1_hip_r.mot");
  std::printf("walking_1 hip_flexion_r over the trial: %.1f .. %.1f deg\n", lo, hi);
  EXPECT_GT(hi - lo, 20);
  const auto& est = engine.functional_centres()[0];
  ASSERT_TRUE(est.has_value());
  const auto& sph = engine.functional_sphere_centres()[0];
  std::printf("walking_1 functional hip centre (Kirk): %.1f mm from the scaled model's HJC (standard error %.1f mm, "
              "conditioning %.3f, confidence %.2f); sphere fit %.1f mm\n",
              (est->centre - scaled.joints[0].centre).norm() * 1e3, est->standard_error_m * 1e3, est->conditioning,
              est->confidence, (sph->centre - scaled.joints[0].centre).norm() * 1e3);
}

}  // namespace
