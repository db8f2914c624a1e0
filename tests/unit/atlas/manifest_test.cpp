// Atlas manifests: the shipped LHDL manifest resolved against ../shared/data and checked
// against the dataset's figures and the .osim's own kinematics; manifest → bundle → manifest
// round trips; a model exported as a manifest resolves back to itself; bad manifests fail
// with the file and the name that is wrong.
#include <atlas/bundle.hpp>
#include <atlas/manifest.hpp>
#include <geometry/validation.hpp>
#include <io/error.hpp>
#include <io/nms.hpp>
#include <io/osim.hpp>
#include <model/kinematics.hpp>
#include <model/phantom.hpp>

#include "model_equal.hpp"

#include <gtest/gtest.h>

#include "support/data_root.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

namespace {

using namespace msk;
namespace fs = std::filesystem;

const fs::path kManifest = fs::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_hip.textproto";

// ctest sets MSK_DATA_ROOT; a bare run of the binary uses the checkout's neighbour.
using msk::test_data::data_root;

const model::PatientModel& lhdl() {
  static const model::PatientModel m = atlas::resolve_manifest(kManifest, {.data_root = data_root()});
  return m;
}

fs::path temp_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("msk-manifest-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

TEST(LhdlManifest, MeshVolumesEqualTheNmsSurfaceMass) {
  const auto nms = io::read_nms(data_root() / "lhdl-hip" / "_LHDL_hip_r_dataset.nms");
  auto mass_of = [&](int64_t item) {
    for (const auto& s : nms.surfaces())
      if (s.item_id == item && s.surface_mass) return *s.surface_mass * 1e-9;  // mm³ → m³
    throw std::runtime_error("no SURFACE_MASS for item " + std::to_string(item));
  };
  // The bones carry NMSBuilder's SURFACE_MASS; the muscles do not (the README's cm³ figures).
  const std::map<std::string, std::pair<double, double>> expected{
      {"pelvis", {mass_of(523) + mass_of(524) + mass_of(525), 1e-6}},
      {"femur_r", {mass_of(123), 1e-6}},
      {"gluteus_maximus_r", {585.3e-6, 1e-3}},
      {"gluteus_medius_r", {256.8e-6, 1e-3}},
      {"iliacus_r", {95.2e-6, 1e-3}},
      {"psoas_r", {103.5e-6, 1e-3}}};
  ASSERT_EQ(lhdl().meshes.size(), expected.size());
  for (const auto& part : lhdl().meshes) {
    const auto [volume, tolerance] = expected.at(part.name);
    EXPECT_NEAR(geometry::enclosed_volume(part.mesh) / volume, 1.0, tolerance) << part.name;
  }
  // The pelvis merges three bones: its vertices are the three files' less the repaired ones.
  const auto* pelvis = lhdl().find_mesh("pelvis");
  EXPECT_GT(pelvis->mesh.vertex_count(), 130000);
  EXPECT_LE(pelvis->mesh.vertex_count(), 45000 + 45000 + 44964);
  EXPECT_EQ(pelvis->kind, model::PartKind::bone);
  EXPECT_EQ(lhdl().find_mesh("psoas_r")->kind, model::PartKind::muscle);
}

TEST(LhdlManifest, LandmarksComeFromTheNmsAndTheOsim) {
  const auto* pelvis = lhdl().find_region("pelvis");
  const auto* femur = lhdl().find_region("femur_r");
  ASSERT_NE(pelvis, nullptr);
  ASSERT_NE(femur, nullptr);
  std::vector<std::string> names;
  for (const auto& l : pelvis->landmarks) {
    names.push_back(l.name);
    EXPECT_TRUE(l.motion_landmark);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"L_ASIS", "R_ASIS", "R_PSIS", "L_PSIS"}));
  // HJC from the .nms cloud, in metres in the CT frame.
  const auto hjc =
      std::find_if(femur->landmarks.begin(), femur->landmarks.end(), [](const auto& l) { return l.name == "HJC"; });
  ASSERT_NE(hjc, femur->landmarks.end());
  EXPECT_FALSE(hjc->motion_landmark);
  // The osim's R_HJC marker is the same point to within a millimetre.
  EXPECT_LT((hjc->position - Eigen::Vector3d(0.143478, 0.243439, -0.43267)).norm(), 1e-3);
  int motion = 0;
  for (const auto& l : femur->landmarks) motion += l.motion_landmark;
  EXPECT_EQ(motion, 2);  // R_Med_Epi and R_Lat_Epi from the osim
}

TEST(LhdlManifest, HipMovesTheFemurAsTheOsimJointDoes) {
  const auto osim = io::read_osim(data_root() / "lhdl-hip" / "LHDL_hip_r.osim");
  const auto* oj = osim.find_joint("hip_r");
  ASSERT_NE(oj, nullptr);
  model::Joint hip = *lhdl().find_joint("hip_r");
  ASSERT_EQ(hip.coordinates.size(), 3u);
  EXPECT_EQ(hip.coordinates[0].name, "hip_flexion_r");
  EXPECT_EQ(hip.kind, model::JointKind::ball);
  EXPECT_NEAR(hip.coordinates[0].range_max, 1.5707963267949, 1e-12);
  // The rest pose (CT pose) is not OpenSim's zero pose: the rest values are not all zero.
  EXPECT_GT(std::abs(hip.coordinates[0].rest_value) + std::abs(hip.coordinates[1].rest_value) +
                std::abs(hip.coordinates[2].rest_value),
            0.05);
  // The manifest centres the joint at the .nms HJC; OpenSim at its joint location: compare
  // the kinematics about OpenSim's centre.
  hip.centre = oj->location_in_parent;
  auto transform = [](const Eigen::Vector3d& euler, const Eigen::Vector3d& t) {
    Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
    x.linear() = io::osim::rotation_xyz(euler);
    x.translation() = t;
    return x;
  };
  const Eigen::Isometry3d parent = transform(oj->orientation_in_parent, oj->location_in_parent);
  const Eigen::Isometry3d child = transform(oj->orientation_in_child, oj->location_in_child);
  const Eigen::Vector3d epicondyle = osim.find_marker("R_Lat_Epi")->location;
  for (const std::array<double, 3>& q :
       {std::array{0.0, 0.0, 0.0}, std::array{0.6, -0.2, 0.3}, std::array{-0.1, 0.4, -0.5}}) {
    Eigen::Isometry3d r = Eigen::Isometry3d::Identity();
    r.linear() = (Eigen::AngleAxisd(q[0], Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(q[1], Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(q[2], Eigen::Vector3d::UnitY()))
                     .toRotationMatrix();
    const Eigen::Vector3d opensim = parent * r * child.inverse() * epicondyle;
    const Eigen::Vector3d ours = model::joint_motion(hip, q) * epicondyle;
    EXPECT_LT((ours - opensim).norm(), 1e-5) << "q = " << q[0] << " " << q[1] << " " << q[2];
  }
  // At the rest values the femur is in its CT pose.
  std::vector<double> rest;
  for (const auto& c : hip.coordinates) rest.push_back(c.rest_value);
  test::expect_near(model::joint_motion(hip, rest) * epicondyle, epicondyle, 1e-12, "rest pose");
}

TEST(LhdlManifest, MusclesCarryTheirAreasAndLinesOfAction) {
  const auto* gmax = lhdl().find_muscle("gluteus_maximus_r");
  ASSERT_NE(gmax, nullptr);
  const auto nms = io::read_nms(data_root() / "lhdl-hip" / "_LHDL_hip_r_dataset.nms");
  EXPECT_EQ(gmax->origin_area.size(), nms.landmarks("LC_SET_Ori_1_R_M081_Glut_Max").size() +
                                          nms.landmarks("LC_SET_Ori_2_R_M081_Glut_Max").size());
  ASSERT_EQ(gmax->lines.size(), 3u);
  EXPECT_EQ(gmax->lines[0].name, "glut_max1_r");
  EXPECT_EQ(gmax->lines[0].points.front().region, "pelvis");
  EXPECT_EQ(gmax->lines[0].points.back().region, "femur_r");
  EXPECT_EQ(gmax->fibre_template, model::FibreTemplate::fanned);
  const auto* psoas = lhdl().find_muscle("psoas_r");
  ASSERT_EQ(psoas->lines.size(), 1u);
  bool conditional = false;
  for (const auto& p : psoas->lines[0].points) conditional = conditional || p.coordinate == "hip_flexion_r";
  EXPECT_TRUE(conditional) << "the psoas via point is conditional on hip flexion";
  EXPECT_EQ(lhdl().muscles.size(), 4u);
}

TEST(LhdlManifest, RoundTripsThroughABundle) {
  const fs::path dir = temp_dir("bundle");
  const std::string text = atlas::read_manifest_text(kManifest);
  atlas::write_bundle(dir / "lhdl.mskb", lhdl(), text);
  const std::string stored = atlas::bundle_manifest_text(dir / "lhdl.mskb");
  EXPECT_EQ(stored, atlas::canonical_manifest_text(text));
  test::expect_same_model(atlas::read_bundle(dir / "lhdl.mskb"), lhdl());
  // The stored manifest resolves to the same model again.
  test::expect_same_model(
      atlas::resolve_manifest_text(stored, "stored", kManifest.parent_path(), {.data_root = data_root()}), lhdl());
  fs::remove_all(dir);
}

TEST(ManifestExport, PhantomResolvesBackToItself) {
  const fs::path dir = temp_dir("export");
  const auto phantom = model::make_phantom_model();
  atlas::export_manifest(phantom, dir / "phantom.textproto");
  EXPECT_TRUE(fs::exists(dir / "phantom_meshes"));
  // No data root: the mesh files resolve beside the manifest.
  const auto back =
      atlas::resolve_manifest(dir / "phantom.textproto", {.data_root = "/nonexistent", .repair_meshes = false});
  test::expect_same_model(back, phantom);
  fs::remove_all(dir);
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

TEST(ManifestErrors, NameTheFileLineAndMissingItem) {
  const fs::path dir = temp_dir("errors");
  write(dir / "syntax.textproto", "subject: \"x\"\nparts { name: \"a\" kind: NOT_A_KIND }\n");
  try {
    (void)atlas::read_manifest_text(dir / "syntax.textproto");
    FAIL() << "accepted";
  } catch (const io::ParseError& e) {
    EXPECT_EQ(e.where(), 2u) << e.what();
    EXPECT_EQ(e.file(), (dir / "syntax.textproto").string());
  }
  write(dir / "missing.textproto",
        "regions { name: \"r\" }\nparts { name: \"a\" region: \"r\" files: \"nowhere.vtk\" }\n");
  try {
    (void)atlas::resolve_manifest(dir / "missing.textproto");
    FAIL() << "accepted";
  } catch (const io::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.vtk"), std::string::npos) << e.what();
  }
  const std::string cloud =
      "nms_file: \"lhdl-hip/_LHDL_hip_r_dataset.nms\"\nregions { name: \"r\" }\n"
      "landmarks { region: \"r\" nms_cloud: \"NO_SUCH_CLOUD\" }\n";
  write(dir / "cloud.textproto", cloud);
  try {
    (void)atlas::resolve_manifest(dir / "cloud.textproto", {.data_root = data_root()});
    FAIL() << "accepted";
  } catch (const model::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("NO_SUCH_CLOUD"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cloud.textproto"), std::string::npos) << e.what();
  }
  write(dir / "region.textproto", "regions { name: \"r\" }\nlandmarks { region: \"elsewhere\" }\n");
  EXPECT_THROW((void)atlas::resolve_manifest(dir / "region.textproto"), model::ModelError);
  fs::remove_all(dir);
}

}  // namespace
