// The LHDL hip atlas scaled to the subject of vicon-walking/walking_1.c3d (pelvis markers,
// femoral condyle markers, a regression hip centre) with each method: the report is printed,
// every output mesh keeps the atlas's topology and stays closed, the targets are met.
#include <atlas/manifest.hpp>
#include <geometry/validation.hpp>
#include <io/c3d.hpp>
#include <scaling/patient_landmarks.hpp>
#include <scaling/scaling.hpp>

#include <gtest/gtest.h>

#include "support/data_root.hpp"

#include <cstdlib>
#include <filesystem>
#include <iostream>

namespace {

using namespace msk;
namespace fs = std::filesystem;

using msk::test_data::data_root;

const model::PatientModel& atlas() {
  static const model::PatientModel m =
      atlas::resolve_manifest(fs::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_hip.textproto", {.data_root = data_root()});
  return m;
}

scaling::PatientLandmarks walking_subject() {
  const auto trial = io::read_c3d(data_root() / "vicon-walking" / "walking_1.c3d").trial;
  const auto mapping =
      scaling::read_marker_mapping(fs::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_vicon_walking_mapping.csv");
  auto p = scaling::landmarks_from_static_trial(trial, mapping, {.first_frame = 0, .frame_count = 10});
  auto at = [&](const char* n) { return p.find(n)->position; };
  p.landmarks.push_back(
      {.name = "HJC",
       .position = scaling::regression_hip_centre(at("R_ASIS"), at("L_ASIS"), at("R_PSIS"), at("L_PSIS"), true),
       .kind = scaling::LandmarkKind::derived});
  return p;
}

void expect_valid_output(const model::PatientModel& scaled) {
  ASSERT_EQ(scaled.meshes.size(), atlas().meshes.size());
  for (size_t m = 0; m < scaled.meshes.size(); ++m) {
    const auto& out = scaled.meshes[m].mesh;
    EXPECT_TRUE(out.vertices.allFinite()) << scaled.meshes[m].name;
    EXPECT_EQ(out.triangles, atlas().meshes[m].mesh.triangles) << scaled.meshes[m].name;
    const auto before = geometry::validate(atlas().meshes[m].mesh, {.self_intersections = false});
    const auto after = geometry::validate(out, {.self_intersections = false});
    EXPECT_EQ(after.closed, before.closed) << scaled.meshes[m].name;
    EXPECT_EQ(after.two_manifold, before.two_manifold) << scaled.meshes[m].name;
    EXPECT_GT(after.volume_m3, 0) << scaled.meshes[m].name;
  }
}

class ScalingLhdl : public testing::TestWithParam<scaling::Method> {};

TEST_P(ScalingLhdl, ScalesTheAtlasToTheWalkingSubject) {
  const auto result = scaling::scale_model(atlas(), walking_subject(), {.method = GetParam()});
  std::cout << scaling::to_text(result.report);
  expect_valid_output(result.model);
  // The subject is larger than the 167 cm specimen: muscle volumes grow.
  for (const auto& m : result.report.muscles) EXPECT_GT(m.volume_change_percent, 0) << m.name;
  const double bound = GetParam() == scaling::Method::marker_pair ? 0.05 : 0.002;
  EXPECT_LE(result.report.landmark_max_m, bound);
  if (GetParam() == scaling::Method::laplacian)
    for (const auto& m : result.report.muscles) {
      EXPECT_LE(m.inside_bone_after, m.inside_bone_before) << m.name;
      EXPECT_LE(m.attachment_drift_max_m, 0.5e-3) << m.name;
    }
}

INSTANTIATE_TEST_SUITE_P(Methods, ScalingLhdl,
                         testing::Values(scaling::Method::marker_pair, scaling::Method::thin_plate_spline,
                                         scaling::Method::laplacian),
                         [](const auto& info) {
                           std::string n = scaling::to_string(info.param);
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

TEST(ScalingLhdlErrors, AMissingLandmarkNamesTheMarker) {
  const auto trial = io::read_c3d(data_root() / "vicon-walking" / "walking_1.c3d").trial;
  try {
    (void)scaling::landmarks_from_static_trial(trial, {{.marker = "NOT_A_MARKER", .landmark = "R_ASIS"}});
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("NOT_A_MARKER"), std::string::npos) << e.what();
  }
}

}  // namespace
