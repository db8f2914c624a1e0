// Patient models from OpenSim models: OpenSim's functions, forward kinematics of a hand-written
// model against hand-computed values, and the gait2392 subject against its static trial.
#include <atlas/osim_patient.hpp>

#include <io/osim.hpp>
#include <io/trc.hpp>
#include <model/errors.hpp>
#include <model/kinematics.hpp>

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <numbers>
#include <span>
#include <utility>

namespace msk::atlas {
namespace {

using Vec3 = Eigen::Vector3d;
using io::osim::Function;
using io::osim::FunctionType;

std::filesystem::path data_file(const std::string& relative) {
  const char* root = std::getenv("MSK_DATA_ROOT");
  if (root == nullptr) return {};
  const auto p = std::filesystem::path(root) / relative;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

io::OsimModel parse(const std::string& text) {
  return io::parse_osim(std::as_bytes(std::span<const char>(text.data(), text.size())), "tiny.osim");
}

// ground -pin-> a -custom-> b. The pin's parent frame is turned 90° about x and lifted 1 m;
// a hangs 0.5 m along its x from the pin axis. The custom joint sits 1 m along a's x:
// R = Rz(r) Ry(0.2) Rx(s), p = (0.1 r, 0.5, 0) in its parent frame.
const char* kTiny = R"(<?xml version="1.0" encoding="UTF-8"?>
<OpenSimDocument Version="40000"><Model name="tiny">
 <Ground name="ground"/>
 <BodySet><objects><Body name="a"><mass>1</mass></Body><Body name="b"><mass>1</mass></Body></objects></BodySet>
 <JointSet><objects>
  <PinJoint name="pin"><socket_parent_frame>ground_offset</socket_parent_frame>
   <socket_child_frame>a_offset</socket_child_frame>
   <coordinates><Coordinate name="q"><default_value>0.3</default_value></Coordinate></coordinates>
   <frames><PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent>
     <translation>0 1 0</translation><orientation>1.5707963267948966 0 0</orientation></PhysicalOffsetFrame>
    <PhysicalOffsetFrame name="a_offset"><socket_parent>/bodyset/a</socket_parent>
     <translation>0.5 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames></PinJoint>
  <CustomJoint name="custom"><socket_parent_frame>a_offset2</socket_parent_frame>
   <socket_child_frame>/bodyset/b</socket_child_frame>
   <coordinates><Coordinate name="r"><default_value>0.4</default_value><range>-1 1</range></Coordinate>
    <Coordinate name="s"><default_value>-0.25</default_value></Coordinate></coordinates>
   <frames><PhysicalOffsetFrame name="a_offset2"><socket_parent>/bodyset/a</socket_parent>
     <translation>1 0 0</translation></PhysicalOffsetFrame></frames>
   <SpatialTransform>
    <TransformAxis name="rotation1"><coordinates>r</coordinates><axis>0 0 1</axis>
     <LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction></TransformAxis>
    <TransformAxis name="rotation2"><coordinates></coordinates><axis>0 1 0</axis>
     <Constant name="function"><value>0.2</value></Constant></TransformAxis>
    <TransformAxis name="rotation3"><coordinates>s</coordinates><axis>1 0 0</axis>
     <LinearFunction name="function"><coefficients>1 0</coefficients></LinearFunction></TransformAxis>
    <TransformAxis name="translation1"><coordinates>r</coordinates><axis>1 0 0</axis>
     <LinearFunction name="function"><coefficients>0.1 0</coefficients></LinearFunction></TransformAxis>
    <TransformAxis name="translation2"><coordinates></coordinates><axis>0 1 0</axis>
     <Constant name="function"><value>0.5</value></Constant></TransformAxis>
    <TransformAxis name="translation3"><coordinates></coordinates><axis>0 0 1</axis>
     <Constant name="function"><value>0</value></Constant></TransformAxis>
   </SpatialTransform></CustomJoint>
 </objects></JointSet>
 <MarkerSet><objects><Marker name="mb"><socket_parent_frame>/bodyset/b</socket_parent_frame>
   <location>0 0 1</location></Marker></objects></MarkerSet>
</Model></OpenSimDocument>)";

Eigen::Matrix3d rot(const Vec3& axis, double angle) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

TEST(osim_patient, PinJointMatchesHandComputedPose) {
  const io::OsimModel m = parse(kTiny);
  for (const double q : {0.0, 0.3, std::numbers::pi / 2, -1.1}) {
    const auto poses = osim_body_poses(m, osim_coordinate_values(m, {{"q", q}}));
    // Origin of a: (0,1,0) + Rx(90°) Rz(q) (-0.5, 0, 0) = (-0.5 cos q, 1, -0.5 sin q).
    EXPECT_LE((poses.at("a").translation - Vec3(-0.5 * std::cos(q), 1, -0.5 * std::sin(q))).norm(), 1e-12) << q;
    // a's y axis: Rx(90°) Rz(q) e_y = (-sin q, 0, cos q).
    EXPECT_LE((poses.at("a").rotation * Vec3::UnitY() - Vec3(-std::sin(q), 0, std::cos(q))).norm(), 1e-12) << q;
  }
}

TEST(osim_patient, CustomJointRotatesThenTranslatesInParentFrame) {
  const io::OsimModel m = parse(kTiny);
  const double q = 0.3, r = 0.4, s = -0.25;
  const auto poses = osim_body_poses(m, osim_coordinate_values(m));
  // b in a: T(1,0,0) * (R, p) with R = Rz(r) Ry(0.2) Rx(s) and p = (0.1 r, 0.5, 0) (not rotated by R).
  const Eigen::Matrix3d r_ga = rot(Vec3::UnitX(), std::numbers::pi / 2) * rot(Vec3::UnitZ(), q);
  const Vec3 o_a(-0.5 * std::cos(q), 1, -0.5 * std::sin(q));
  const Eigen::Matrix3d r_ab = rot(Vec3::UnitZ(), r) * rot(Vec3::UnitY(), 0.2) * rot(Vec3::UnitX(), s);
  const Vec3 o_b = o_a + r_ga * (Vec3(1, 0, 0) + Vec3(0.1 * r, 0.5, 0));
  EXPECT_LE((poses.at("b").translation - o_b).norm(), 1e-12);
  EXPECT_LE((poses.at("b").rotation.toRotationMatrix() - r_ga * r_ab).norm(), 1e-12);
  // The model's landmark is that pose applied to the marker's location.
  const model::PatientModel pm = osim_patient(m, "tiny.osim").model;
  const model::Region* b = pm.find_region("b");
  ASSERT_NE(b, nullptr);
  ASSERT_EQ(b->landmarks.size(), 1U);
  EXPECT_TRUE(b->landmarks[0].motion_landmark);
  EXPECT_LE((b->landmarks[0].position - (o_b + r_ga * r_ab * Vec3::UnitZ())).norm(), 1e-12);
}

TEST(osim_patient, ModelJointsReproduceRotationsAboutTheirCentres) {
  const io::OsimModel m = parse(kTiny);
  const OsimPatient p = osim_patient(m, "tiny.osim");
  EXPECT_EQ(p.model.subject, "tiny");
  ASSERT_EQ(p.model.regions.size(), 2U);
  EXPECT_EQ(p.model.regions[0].parent, "");
  EXPECT_EQ(p.model.regions[1].parent, "a");
  const model::Joint* pin = p.model.find_joint("pin");
  const model::Joint* custom = p.model.find_joint("custom");
  ASSERT_TRUE(pin && custom);
  EXPECT_EQ(pin->kind, model::JointKind::free);  // the joint from the ground
  EXPECT_EQ(pin->parent_region, "");
  EXPECT_EQ(custom->kind, model::JointKind::ball);
  ASSERT_EQ(custom->coordinates.size(), 2U);
  EXPECT_EQ(custom->coordinates[0].name, "r");
  EXPECT_EQ(custom->coordinates[0].rest_value, 0.4);
  EXPECT_EQ(custom->coordinates[0].range_max, 1.0);
  // r's translation is frozen at the pose, and said so.
  ASSERT_EQ(p.warnings.size(), 1U);
  EXPECT_NE(p.warnings[0].find("'custom'"), std::string::npos) << p.warnings[0];
  EXPECT_NE(p.warnings[0].find("'r'"), std::string::npos) << p.warnings[0];
  // Moving s (no translation follows it) with the model joint gives OpenSim's pose of b.
  const model::Region* b = p.model.find_region("b");
  const auto moved = osim_body_poses(m, osim_coordinate_values(m, {{"s", 0.7}}));
  const std::vector<double> qs{0.4, 0.7};
  const model::Pose ours = model::joint_motion(*custom, qs) * b->rest_pose;
  EXPECT_LE((ours.translation - moved.at("b").translation).norm(), 1e-12);
  EXPECT_LE(ours.rotation.angularDistance(moved.at("b").rotation), 1e-12);
  // Moving the pin moves a about the pin axis.
  const auto pinned = osim_body_poses(m, osim_coordinate_values(m, {{"q", -0.6}}));
  const std::vector<double> qp{-0.6};
  const model::Pose a = model::joint_motion(*pin, qp) * p.model.find_region("a")->rest_pose;
  EXPECT_LE((a.translation - pinned.at("a").translation).norm(), 1e-12);
  EXPECT_LE(a.rotation.angularDistance(pinned.at("a").rotation), 1e-12);
  EXPECT_THROW(osim_patient(m, "tiny.osim", {.pose = {{"nope", 1.0}}}), model::ModelError);
}

TEST(osim_patient, SimmSplineReproducesCubicsAndExtrapolatesLinearly) {
  // OpenSim's SimmSpline end conditions reproduce a cubic exactly; a natural spline does not.
  auto cubic = [](double x) { return x * x * x - 2 * x + 1; };
  Function f{.type = FunctionType::simm_spline, .x = {-2, -1.2, 0, 0.5, 1.7, 3}};
  for (const double x : f.x) f.y.push_back(cubic(x));
  for (const double x : {-1.9, -0.3, 0.25, 1.0, 2.9}) EXPECT_NEAR(evaluate_osim_function(f, x), cubic(x), 1e-12) << x;
  Function natural = f;
  natural.type = FunctionType::natural_cubic_spline;
  EXPECT_GT(std::abs(evaluate_osim_function(natural, -1.9) - cubic(-1.9)), 1e-3);
  // Beyond the knots: the end tangent (the cubic's slope there, 3x² - 2).
  EXPECT_NEAR(evaluate_osim_function(f, 4.0), cubic(3) + 1.0 * 25, 1e-9);
  // Three points: the parabola through them.
  const Function parabola{.type = FunctionType::simm_spline, .x = {0, 1, 3}, .y = {0, 1, 9}};
  EXPECT_NEAR(evaluate_osim_function(parabola, 2.0), 4.0, 1e-12);
  const Function line{.type = FunctionType::piecewise_linear_function, .x = {0, 1, 2}, .y = {0, 2, 3}, .scale = 2};
  EXPECT_DOUBLE_EQ(evaluate_osim_function(line, 1.5), 5.0);
  EXPECT_DOUBLE_EQ(evaluate_osim_function(line, -1.0), -4.0);
  const Function poly{.type = FunctionType::polynomial_function, .coefficients = {2, 0, -1}};
  EXPECT_DOUBLE_EQ(evaluate_osim_function(poly, 3.0), 17.0);
  const Function steps{.type = FunctionType::piecewise_constant_function, .x = {0, 1}, .y = {5, 7}};
  EXPECT_EQ(evaluate_osim_function(steps, 0.5), 5.0);
  EXPECT_EQ(evaluate_osim_function(steps, 2.0), 7.0);
  EXPECT_THROW(evaluate_osim_function({.type = FunctionType::unsupported, .class_name = "Sine"}, 0), model::ModelError);
  EXPECT_THROW(evaluate_osim_function({.type = FunctionType::simm_spline, .x = {0, 0}, .y = {1, 2}}, 0),
               model::ModelError);
}

// Kabsch: the rigid transform taking points `from` onto `to` in the least-squares sense.
model::Pose rigid_fit(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  Vec3 cf = Vec3::Zero(), ct = Vec3::Zero();
  for (size_t i = 0; i < from.size(); ++i) {
    cf += from[i] / static_cast<double>(from.size());
    ct += to[i] / static_cast<double>(to.size());
  }
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < from.size(); ++i) h += (from[i] - cf) * (to[i] - ct).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  return {Eigen::Quaterniond(r), ct - r * cf};
}

class gait2392 : public ::testing::Test {
 protected:
  void SetUp() override {
    osim_ = data_file("gait2392-subject01/subject01_simbody.osim");
    if (osim_.empty()) GTEST_FAIL() << "MSK_DATA_ROOT not set or gait2392-subject01 missing";
  }
  std::filesystem::path osim_;
};

TEST_F(gait2392, RegionsParentsLandmarksAndJoints) {
  const OsimPatient p = read_osim_patient(osim_);
  const model::PatientModel& m = p.model;
  EXPECT_EQ(m.subject, p.model.subject);
  ASSERT_EQ(m.regions.size(), 12U);
  const std::map<std::string, std::string> parents{
      {"pelvis", ""},         {"femur_r", "pelvis"},  {"tibia_r", "femur_r"}, {"talus_r", "tibia_r"},
      {"calcn_r", "talus_r"}, {"toes_r", "calcn_r"},  {"femur_l", "pelvis"},  {"tibia_l", "femur_l"},
      {"talus_l", "tibia_l"}, {"calcn_l", "talus_l"}, {"toes_l", "calcn_l"},  {"torso", "pelvis"}};
  size_t landmarks = 0;
  for (const auto& r : m.regions) {
    ASSERT_TRUE(parents.count(r.name)) << r.name;
    EXPECT_EQ(r.parent, parents.at(r.name)) << r.name;
    landmarks += r.landmarks.size();
  }
  EXPECT_EQ(landmarks, 39U);
  ASSERT_EQ(m.joints.size(), 12U);
  EXPECT_EQ(m.find_joint("ground_pelvis")->kind, model::JointKind::free);
  EXPECT_EQ(m.find_joint("hip_r")->kind, model::JointKind::ball);
  EXPECT_EQ(m.find_joint("knee_r")->kind, model::JointKind::hinge);
  EXPECT_EQ(m.find_joint("back")->kind, model::JointKind::ball);
  size_t coordinates = 0;
  for (const auto& j : m.joints) coordinates += j.coordinates.size();
  EXPECT_EQ(coordinates, 20U);  // 23 less pelvis_tx/ty/tz
  // Frozen: pelvis_tx/ty/tz and the two spline translations of each knee; and the knee
  // extensors' moving path points (the patella's), fixed where the pose puts them.
  const auto moving = std::count_if(p.warnings.begin(), p.warnings.end(),
                                    [](const std::string& w) { return w.find("moving point") != std::string::npos; });
  EXPECT_EQ(p.warnings.size() - static_cast<size_t>(moving), 7U);
  EXPECT_EQ(moving, 8);
  // Every muscle a line of action between its first and last point's bodies, no surface.
  ASSERT_EQ(m.muscles.size(), 92U);
  const auto* psoas = m.find_muscle("psoas_r");
  ASSERT_NE(psoas, nullptr);
  EXPECT_EQ(psoas->origin_region, "pelvis");
  EXPECT_EQ(psoas->insertion_region, "femur_r");
  EXPECT_TRUE(psoas->mesh_part.empty());
  ASSERT_EQ(psoas->lines.size(), 1U);
  // Over the pelvic brim by via points (this model has no wrap objects on its paths).
  EXPECT_GT(psoas->lines[0].points.size(), 2U);
  EXPECT_TRUE(psoas->lines[0].obstacles.empty());
  // The pelvis stands at pelvis_ty = 1.015 m; the knee centre lies below the hip centre.
  EXPECT_NEAR(m.find_region("pelvis")->rest_pose.translation.y(), 1.015, 1e-12);
  EXPECT_LT(m.find_joint("knee_r")->centre.y(), m.find_joint("hip_r")->centre.y() - 0.35);
}

TEST_F(gait2392, MeshesInTheModelFrame) {
  const OsimPatient p = read_osim_patient(osim_, {.subject = "s01", .load_meshes = true});
  EXPECT_EQ(p.model.subject, "s01");
  // 15 of the 19 meshes are in the dataset; the torso's four hat_*.vtp are not: skipped.
  EXPECT_EQ(p.model.meshes.size(), 15U);
  size_t skipped = 0;
  for (const auto& w : p.warnings) skipped += w.find("skipped") != std::string::npos ? 1 : 0;
  EXPECT_EQ(skipped, 4U);
  const model::MeshPart* femur = p.model.find_mesh("femur_r_geom_1");
  ASSERT_NE(femur, nullptr);
  EXPECT_EQ(femur->region, "femur_r");
  // The femur spans from about the hip centre down to about the knee centre.
  const double top = femur->mesh.vertices.col(1).maxCoeff();
  const double bottom = femur->mesh.vertices.col(1).minCoeff();
  EXPECT_NEAR(top, p.model.find_joint("hip_r")->centre.y(), 0.06);
  EXPECT_NEAR(bottom, p.model.find_joint("knee_r")->centre.y(), 0.06);
}

TEST_F(gait2392, KneeSplineAtAKnot) {
  const io::OsimModel osim = io::read_osim(osim_);
  const io::osim::Joint* knee = osim.find_joint("knee_r");
  ASSERT_NE(knee, nullptr);
  const Function& ty = knee->spatial_transform[4].function;  // translation2: SimmSpline * 1.14724
  ASSERT_EQ(ty.type, FunctionType::simm_spline);
  EXPECT_NEAR(evaluate_osim_function(ty, -0.523599), -0.399 * 1.14724, 1e-12);
  EXPECT_NEAR(evaluate_osim_function(ty, 2.0944), -0.396 * 1.14724, 1e-12);
  // Knee flexed 60°: the tibia origin sits at the spline's (x, y) in the femur frame.
  const auto poses = osim_body_poses(osim, osim_coordinate_values(osim, {{"knee_angle_r", -1.0472}}));
  const Vec3 in_femur = poses.at("femur_r").inverse() * poses.at("tibia_r").translation;
  EXPECT_NEAR(in_femur.x(), 0.0041 * 1.14724, 1e-12);
  EXPECT_NEAR(in_femur.y(), evaluate_osim_function(ty, -1.0472), 1e-12);
}

// The rotation about `centre` taking points `from` onto `to` in the least-squares sense.
Eigen::Matrix3d rotation_about(const Vec3& centre, const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < from.size(); ++i) h += (from[i] - centre) * (to[i] - centre).transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixV() * d * svd.matrixU().transpose();
}

// The subject of subject01_static.trc stands roughly in the model's default pose: after a
// rigid fit of the three pelvis markers (frame 1), the pelvis and torso markers agree within
// about 1 cm (measured: worst 10.2 mm, Top.Head). The legs stand abducted (feet up to 92 mm
// off), so each leg's markers are compared after one rotation of the whole leg about the
// model's hip centre (measured: 6.2° right, 5.2° left), which leaves the thigh, knee, shank
// and foot markers at knee and ankle angle 0 within 12 mm (mean 4.2 mm): the chain of joint
// frames, knee spline translations included, matches the subject.
TEST_F(gait2392, DefaultPoseMarkersMatchTheStaticTrial) {
  const auto trc = data_file("gait2392-subject01/subject01_static.trc");
  ASSERT_FALSE(trc.empty()) << "subject01_static.trc missing";
  const io::MarkerTrial trial = io::read_trc(trc).trial;
  const model::PatientModel m = patient_model_from_osim(osim_);
  std::map<std::string, std::pair<Vec3, std::string>> markers;  // name -> (model position, region)
  for (const auto& r : m.regions)
    for (const auto& l : r.landmarks) markers[l.name] = {l.position, r.name};
  auto measured = [&](const std::string& name) { return trial.position(0, *trial.marker_index(name)); };
  std::vector<Vec3> from, to;
  for (const char* n : {"R.ASIS", "L.ASIS", "V.Sacral"}) {
    from.push_back(markers.at(n).first);
    to.push_back(measured(n));
  }
  const model::Pose fit = rigid_fit(from, to);
  size_t compared = 0;
  double trunk_worst = 0, leg_worst = 0, leg_sum = 0, leg_raw_worst = 0;
  size_t leg_count = 0;
  for (const char side : {'r', 'l'}) {
    const Vec3 hip = fit * m.find_joint(std::string("hip_") + side)->centre;
    std::vector<std::string> names;
    std::vector<Vec3> model_leg, lab_leg;
    for (const auto& [name, entry] : markers) {
      const std::string& region = entry.second;
      if (region == "pelvis" || region == "torso" || region.back() != side) continue;
      if (!trial.marker_index(name) || !trial.is_valid(0, *trial.marker_index(name))) continue;
      names.push_back(name);
      model_leg.push_back(fit * entry.first);
      lab_leg.push_back(measured(name));
      leg_raw_worst = std::max(leg_raw_worst, (model_leg.back() - lab_leg.back()).norm());
    }
    ASSERT_GE(names.size(), 15U) << side;
    const Eigen::Matrix3d r = rotation_about(hip, model_leg, lab_leg);
    const double angle = Eigen::AngleAxisd(r).angle();
    std::cout << "leg " << side << ": rotation about the hip " << angle * 180 / std::numbers::pi << " deg\n";
    EXPECT_LT(angle, 10 * std::numbers::pi / 180) << side;
    for (size_t i = 0; i < names.size(); ++i) {
      const double e = (hip + r * (model_leg[i] - hip) - lab_leg[i]).norm();
      leg_worst = std::max(leg_worst, e);
      leg_sum += e;
      ++leg_count;
      EXPECT_LT(e, 0.03) << names[i];
    }
    compared += names.size();
  }
  for (const auto& [name, entry] : markers) {
    if (entry.second != "pelvis" && entry.second != "torso") continue;
    if (!trial.marker_index(name)) continue;
    const double e = (fit * entry.first - measured(name)).norm();
    trunk_worst = std::max(trunk_worst, e);
    ++compared;
    EXPECT_LT(e, 0.02) << name;
  }
  std::cout << compared << " markers compared; trunk worst " << trunk_worst * 1e3 << " mm; legs before the hip "
            << "rotation worst " << leg_raw_worst * 1e3 << " mm, after: mean " << leg_sum / leg_count * 1e3
            << " mm, worst " << leg_worst * 1e3 << " mm\n";
  EXPECT_EQ(compared, 39U);
  EXPECT_LT(leg_sum / static_cast<double>(leg_count), 0.01);
}

}  // namespace
}  // namespace msk::atlas
