// Cluster calibration on the phantom: a femur whose model carries only the condyles is
// calibrated from the first frames (condyles + the hip centre the pelvis places), then
// tracked by its thigh cluster alone.
#include <fusion/calibration.hpp>
#include <fusion/engine.hpp>
#include <model/phantom.hpp>

#include <gtest/gtest.h>

namespace {

using namespace msk;

io::MarkerTrial as_trial(const model::PhantomTrial& t) {
  io::MarkerTrial out;
  out.resize(static_cast<Eigen::Index>(t.positions.size()), static_cast<Eigen::Index>(t.marker_names.size()));
  out.marker_names = t.marker_names;
  out.frame_rate_hz = t.rate_hz;
  out.source = "phantom";
  for (size_t f = 0; f < t.positions.size(); ++f) {
    out.times_s[f] = t.times_s[f];
    for (size_t m = 0; m < t.marker_names.size(); ++m)
      if (t.valid[f][m])
        out.set_position(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(m), t.positions[f][m]);
  }
  return out;
}

// The phantom without the thigh markers in its model: they are technical markers now.
model::PatientModel anatomical_only() {
  auto m = model::make_phantom_model();
  std::erase_if(m.regions[1].landmarks, [](const auto& l) { return l.name == "RTHU" || l.name == "RTHD"; });
  return m;
}

TEST(Calibration, ThighClusterFromTheCondylesAndTheHipCentre) {
  const auto full = model::make_phantom_model();
  const auto m = anatomical_only();
  const auto trial = as_trial(model::make_phantom_trial(full, {.frames = 60}));
  const auto anatomical = fusion::make_marker_model(m, trial.marker_names);
  ASSERT_EQ(anatomical.regions[1].markers.size(), 2u);
  const auto r = fusion::calibrate_clusters(m, anatomical, trial,
                                            {.clusters = {{"femur_r", {"RTHU", "RTHD"}}}, .frame_count = 10});
  ASSERT_EQ(r.regions.size(), 1u);
  EXPECT_EQ(r.regions[0].frames_used, 10);
  EXPECT_TRUE(r.regions[0].used_joint_centre);
  const auto& tracked = r.markers.regions[1].markers;
  ASSERT_EQ(tracked.size(), 4u);
  for (const auto& t : tracked) {
    const auto l = std::find_if(full.regions[1].landmarks.begin(), full.regions[1].landmarks.end(),
                                [&](const auto& x) { return x.name == t.marker; });
    ASSERT_NE(l, full.regions[1].landmarks.end());
    EXPECT_LT((t.rest_position - l->position).norm(), 1e-9) << t.marker;
  }
}

TEST(Calibration, TheEngineCalibratesFromTheFirstFramesThenTracksByTheCluster) {
  const auto full = model::make_phantom_model();
  auto pt = model::make_phantom_trial(full, {.frames = 60});
  // After calibration the condyle markers disappear: only the cluster is left on the femur.
  for (size_t f = 30; f < 60; ++f) pt.valid[f][6] = pt.valid[f][7] = false;
  fusion::FusionOptions o;
  o.calibration = {.clusters = {{"femur_r", {"RTHU", "RTHD"}}}, .frame_count = 10};
  o.solver = fusion::FusionSolver::registration;  // the cluster alone places the femur
  o.registration.joint_centre_fallback = true;
  fusion::FusionEngine engine(anatomical_only(), pt.marker_names, pt.rate_hz, o);
  for (size_t f = 0; f < 60; ++f) {
    std::vector<uint8_t> v;
    for (bool b : pt.valid[f]) v.push_back(b ? 1 : 0);
    const auto& out = engine.process(f, pt.positions[f], v);
    EXPECT_EQ(out.calibrated, f >= 9) << "frame " << f;
    const Eigen::Vector3d knee = full.regions[1].landmarks[2].position;
    EXPECT_LT((out.regions[1].motion * knee - pt.region_motion[f][1] * knee).norm(), 1e-9) << "frame " << f;
    if (f >= 30) {
      EXPECT_EQ(out.regions[1].markers_used, 2u) << "frame " << f;
    }
  }
  ASSERT_TRUE(engine.calibration().has_value());
}

TEST(Calibration, BadClustersAreNamed) {
  const auto m = anatomical_only();
  const auto trial = as_trial(model::make_phantom_trial(model::make_phantom_model(), {.frames = 5}));
  const auto anatomical = fusion::make_marker_model(m, trial.marker_names);
  try {
    fusion::calibrate_clusters(m, anatomical, trial, {.clusters = {{"femur_r", {"RTHX"}}}, .frame_count = 5});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("RTHX"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fusion::calibrate_clusters(m, anatomical, trial, {.clusters = {{"tibia", {"RTHU"}}}}),
               std::invalid_argument);
  EXPECT_THROW(
      fusion::calibrate_clusters(m, anatomical, trial, {.clusters = {{"femur_r", {"RTHU"}}}, .first_frame = 9}),
      std::invalid_argument);
}

}  // namespace
