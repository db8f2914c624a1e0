// The .nms (NMSBuilder / ALBA MSF XML) reader on the LHDL hip project: surfaces linked to
// their mesh files with SURFACE_MASS, landmark clouds with names and positions, matrices.
#include <io/nms.hpp>
#include <io/osim.hpp>

#include "model_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <set>

namespace msk::io {
namespace {

constexpr const char* kNms = "lhdl-hip/_LHDL_hip_r_dataset.nms";

void visit(const nms::Node& n, const std::function<void(const nms::Node&)>& f) {
  f(n);
  for (const auto& c : n.children) visit(c, f);
}

TEST(NmsLhdl, SurfacesAreLinkedToTheirMeshFiles) {
  MSK_REQUIRE_DATA(path, kNms);
  const NmsProject p = read_nms(path);
  EXPECT_EQ(p.version, "2.2");
  EXPECT_EQ(p.root.name, "root");
  EXPECT_EQ(p.root.id, -1);
  // NNN of each surface's file and its enclosed volume in cm³ from the dataset README.
  const std::map<std::string, std::pair<int64_t, double>> expected{
      {"S032_R_B000_CTA_Femur", {123, 530.2}},   {"S032_R_B000_CTA_Tibia", {125, 349.4}},
      {"S032_R_B000_CTA_Fibula", {127, 60.9}},   {"S032_R_B000_CTA_Patella", {187, 16.8}},
      {"S032_R_M081_Gluteus-maximus-smooth", {312, 585.3}}, {"S032_R_M082_Gluteus_Medius-smooth", {334, 256.8}},
      {"S032_R_M091_Iliacus-smooth", {365, 95.2}}, {"S032_R_M090_Psoas-smooth", {415, 103.5}},
      {"S032_C_B000_CTA_Sacrum", {523, 245.7}},  {"S032_L_B000_CTA_Iliac", {524, 364.0}},
      {"S032_R_B000_CTA_Iliac", {525, 346.5}}};
  const auto surfaces = p.surfaces();
  ASSERT_EQ(surfaces.size(), 11U);
  std::size_t with_mass = 0;
  for (const auto& s : surfaces) {
    const auto it = expected.find(s.name);
    ASSERT_NE(it, expected.end()) << s.name;
    EXPECT_EQ(s.item_id, it->second.first) << s.name;
    const std::string file_name = "_LHDL_hip_r_dataset." + std::to_string(it->second.first) + ".vtk";
    EXPECT_EQ(s.url, file_name);
    ASSERT_FALSE(s.file.empty()) << s.name;
    EXPECT_TRUE(std::filesystem::is_regular_file(s.file));
    EXPECT_EQ(s.file.filename(), file_name);
    EXPECT_EQ(s.file.parent_path().filename(), "meshes");
    EXPECT_TRUE(s.world_matrix.isIdentity(0.0)) << s.name;
    // The bones carry SURFACE_MASS (their enclosed volume, mm³); the muscle surfaces carry none.
    const bool muscle = s.name.find("_M0") != std::string::npos;
    EXPECT_EQ(s.surface_mass.has_value(), !muscle) << s.name;
    if (s.surface_mass) {
      ++with_mass;
      EXPECT_NEAR(*s.surface_mass / 1000.0, it->second.second, 0.05 + 1e-9) << s.name;
    }
  }
  EXPECT_EQ(with_mass, 7U);
  const nms::Node* sacrum = p.find("S032_C_B000_CTA_Sacrum");
  ASSERT_NE(sacrum, nullptr);
  EXPECT_EQ(sacrum->number("SURFACE_MASS"), 245719.1866853262);
  ASSERT_NE(sacrum->tag("VME_NATURE"), nullptr);
  EXPECT_EQ(sacrum->tag("VME_NATURE")->values, std::vector<std::string>{"NATURAL"});
  // A group's SURFACE_MASS is the sum of its surfaces'.
  for (const char* group : {"Pelvis", "R_thigh", "R_shank"}) {
    const nms::Node* g = p.find(group);
    ASSERT_NE(g, nullptr);
    double sum = 0.0;
    for (const auto& c : g->children) sum += c.is_surface() ? c.number("SURFACE_MASS").value_or(0.0) : 0.0;
    EXPECT_NEAR(g->number("SURFACE_MASS").value_or(-1.0), sum, 1e-6 * sum) << group;
  }
  const nms::Tag* inertia = p.find("Pelvis")->tag("INERTIAL_TENSOR_COMPONENTS");
  ASSERT_NE(inertia, nullptr);
  EXPECT_EQ(inertia->numbers.size(), 9U);
}

TEST(NmsLhdl, LandmarkClouds) {
  MSK_REQUIRE_DATA(path, kNms);
  const NmsProject p = read_nms(path);
  const std::map<std::string, std::size_t> expected{
      {"LC_SET_Ori_1_R_M081_Glut_Max", 21}, {"LC_SET_Ori_2_R_M081_Glut_Max", 22},
      {"LC_SET_Ins_1_R_M081_Glut_Max", 11}, {"LC_SET_Ins_2_R_M081_Glut_Max", 6},
      {"LC_SET_Ori_1_R_M082_Glut_Med", 38}, {"LC_SET_Ins_1_R_M082_Glut_Med", 17},
      {"LC_SET_Ori_1_R_M091_Iliacus", 40},  {"LC_SET_Ins_1_R_M091_Iliacus", 7},
      {"LC_SET_Ori_1_R_M090_Psoas_maj", 5}, {"LC_SET_Ori_2_R_M090_Psoas_maj", 7},
      {"LC_SET_Ori_3_R_M090_Psoas_maj", 8}, {"LC_SET_Ori_4_R_M090_Psoas_maj", 6},
      {"LC_SET_Ins_1_R_M090_Psoas_maj", 7}, {"BL_R_Thigh_Ref_system", 4}};
  const auto clouds = p.landmark_clouds();
  ASSERT_EQ(clouds.size(), expected.size());
  std::size_t total = 0;
  for (const nms::Node* cloud : clouds) {
    const auto it = expected.find(cloud->name);
    ASSERT_NE(it, expected.end()) << cloud->name;
    const auto landmarks = p.landmarks(cloud->name);
    EXPECT_EQ(landmarks.size(), it->second) << cloud->name;
    total += landmarks.size();
    EXPECT_TRUE(cloud->world_matrix.isIdentity(0.0)) << cloud->name;
    if (cloud->name.rfind("LC_SET_", 0) != 0) continue;
    // Attachment clouds name their landmarks 1..N, stored out of numeric order.
    std::set<std::string> names;
    for (const auto& l : landmarks) names.insert(l.name);
    std::set<std::string> numbers;
    for (std::size_t k = 1; k <= it->second; ++k) numbers.insert(std::to_string(k));
    EXPECT_EQ(names, numbers) << cloud->name;
  }
  const std::string text = model_test::slurp(path);
  EXPECT_EQ(total, model_test::count(text, "Type=\"albaVMELandmark\""));
  const auto glut = p.landmarks("LC_SET_Ori_1_R_M081_Glut_Max");
  EXPECT_EQ(glut[2].name, "11");  // file order, not numeric order

  const auto thigh = p.landmarks("BL_R_Thigh_Ref_system");
  std::map<std::string, Eigen::Vector3d> at;
  for (const auto& l : thigh) at[l.name] = l.position_mm;
  ASSERT_EQ(at.size(), 4U);
  EXPECT_EQ(at["R_Med_Epi"], Eigen::Vector3d(163.1337432861328, 279.8137512207031, -830.5016479492188));
  EXPECT_EQ(at["R_Lat_Condyle"], Eigen::Vector3d(83.36423492431641, 286.7611083984375, -823.8438110351563));
  EXPECT_EQ(at["Mid_Condyle"], Eigen::Vector3d(123.2489929199219, 283.2874145507813, -827.1727294921875));
  EXPECT_EQ(at["HJC"], Eigen::Vector3d(143.478, 243.439, -432.6695));
  EXPECT_THROW((void)p.landmarks("Pelvis"), std::out_of_range);
  EXPECT_THROW((void)p.landmarks("no such cloud"), std::out_of_range);

  // The .osim markers of the same specimen sit at these landmarks (metres vs millimetres).
  MSK_REQUIRE_DATA(osim_path, "lhdl-hip/LHDL_hip_r.osim");
  const OsimModel model = read_osim(osim_path);
  EXPECT_LE((model.find_marker("R_Med_Epi")->location - at["R_Med_Epi"] / 1000.0).norm(), 1e-6);
  EXPECT_LE((model.find_marker("R_HJC")->location - at["HJC"] / 1000.0).norm(), 1e-6);
  EXPECT_LE((model.find_joint("hip_r")->location_in_parent - at["HJC"] / 1000.0).norm(), 1e-6);
}

TEST(NmsLhdl, TreeMatricesAndLinks) {
  MSK_REQUIRE_DATA(path, kNms);
  const NmsProject p = read_nms(path);
  std::size_t groups = 0;
  visit(p.root, [&](const nms::Node& n) {
    if (n.is_group() || n.is_landmark_cloud()) {
      EXPECT_TRUE(n.matrix.isIdentity(0.0)) << n.name;
      groups += n.is_group() ? 1 : 0;
    }
    if (n.is_landmark()) {
      EXPECT_EQ(n.world_matrix, n.matrix) << n.name;  // parents are identity
    }
  });
  EXPECT_EQ(groups, 10U);
  ASSERT_EQ(p.root.children.size(), 3U);
  EXPECT_EQ(p.root.children[0].name, "Pelvis");
  const nms::Node* thigh = p.root.child("Right_Leg")->child("R_thigh");
  ASSERT_NE(thigh, nullptr);
  EXPECT_EQ(thigh->id, 73);
  EXPECT_EQ(thigh->type, "albaVMEGroup");
  const nms::Node* meter = p.find("femur_r_length");
  ASSERT_NE(meter, nullptr);
  EXPECT_EQ(meter->type, "albaVMEMeter");
  ASSERT_EQ(meter->links.size(), 2U);
  EXPECT_EQ(meter->links[1].name, "StartVME");
  EXPECT_EQ(meter->links[1].node_id, 1301);  // HJC
  EXPECT_EQ(p.find("HJC")->id, 1301);
  // Matrices are row-major with the translation in the last column.
  EXPECT_EQ(p.find("HJC")->matrix(0, 3), 143.478);
  EXPECT_EQ(p.find("HJC")->matrix(3, 3), 1.0);
}

TEST(NmsLhdl, ExplicitDataDirectoriesAndParseFromMemory) {
  MSK_REQUIRE_DATA(path, kNms);
  const std::string text = model_test::slurp(path);
  const NmsProject none = parse_nms(model_test::bytes_of(text), "memory.nms");
  for (const auto& s : none.surfaces()) EXPECT_TRUE(s.file.empty()) << s.name;
  const NmsProject found = parse_nms(model_test::bytes_of(text), "memory.nms",
                                     {.data_directories = {path.parent_path() / "meshes"}});
  for (const auto& s : found.surfaces()) EXPECT_FALSE(s.file.empty()) << s.name;
  EXPECT_TRUE(found.root == read_nms(path, {.data_directories = {path.parent_path() / "meshes"}}).root);
}

TEST(NmsSynthetic, ComposesMatricesDownTheTreeAndPicksTheEarliestMatrix) {
  const std::string text = R"(<MSF Version="2.2"><Root Id="-1" Name="root" Type="albaVMERoot"><Children NumberOfItems="1">
<Node Id="1" Name="group" Type="albaVMEGroup"><Children NumberOfItems="2">
<Node Id="2" Name="bone" Type="albaVMESurface"><MatrixVector NumberOfItems="2">
<Matrix TimeStamp="1">1 0 0 5 0 1 0 0 0 0 1 0 0 0 0 1</Matrix><Matrix TimeStamp="0">1 0 0 1 0 1 0 2 0 0 1 3 0 0 0 1</Matrix>
</MatrixVector></Node>
<Node Id="3" Name="cloud" Type="albaVMELandmarkCloud"><Children NumberOfItems="1">
<Node Id="4" Name="tip" Type="albaVMELandmark"><MatrixVector NumberOfItems="1"><Matrix>1 0 0 10 0 1 0 20 0 0 1 30 0 0 0 1</Matrix></MatrixVector></Node>
</Children><MatrixVector NumberOfItems="0"/></Node></Children>
<MatrixVector NumberOfItems="1"><Matrix TimeStamp="0">0 -1 0 100 1 0 0 0 0 0 1 0 0 0 0 1</Matrix></MatrixVector>
<Transform>1 0 0 7 0 1 0 7 0 0 1 7 0 0 0 1</Transform></Node>
</Children><Transform>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</Transform></Root></MSF>)";
  const NmsProject p = parse_nms(model_test::bytes_of(text), "synthetic.nms");
  const auto surfaces = p.surfaces();
  ASSERT_EQ(surfaces.size(), 1U);
  // group: Rz(90°) then +100 x (its MatrixVector wins over its Transform); bone at time 0: (1, 2, 3).
  EXPECT_EQ(Eigen::Vector3d(surfaces[0].world_matrix.block<3, 1>(0, 3)), Eigen::Vector3d(98, 1, 3));
  EXPECT_TRUE(surfaces[0].file.empty());
  EXPECT_FALSE(surfaces[0].surface_mass.has_value());
  const auto tip = p.landmarks("cloud");
  ASSERT_EQ(tip.size(), 1U);
  EXPECT_EQ(tip[0].position_mm, Eigen::Vector3d(80, 10, 30));
}

}  // namespace
}  // namespace msk::io
