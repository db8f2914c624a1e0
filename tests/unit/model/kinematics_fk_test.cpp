// Whole-model forward kinematics: region_motions composes parent motion * joint motion down
// the region tree, takes missing coordinates at their rest values and rejects broken trees.
#include <model/errors.hpp>
#include <model/kinematics.hpp>
#include <model/phantom.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace {

using namespace msk::model;

constexpr double kDeg = std::numbers::pi / 180.0;

const PatientModel& phantom() {
  static const PatientModel m =
      make_phantom_model({.bone_rings = 8, .bone_segments = 8, .muscle_rings = 6, .muscle_segments = 6});
  return m;
}

const Landmark& landmark(const Region& region, const std::string& name) {
  for (const Landmark& l : region.landmarks)
    if (l.name == name) return l;
  throw std::runtime_error("no landmark " + name);
}

void expect_pose_near(const Pose& a, const Pose& b, double tol = 1e-12) {
  EXPECT_NEAR(a.rotation.angularDistance(b.rotation), 0.0, tol);
  EXPECT_NEAR((a.translation - b.translation).norm(), 0.0, tol);
}

TEST(RegionMotions, RestCoordinatesLeaveEveryRegionAtRest) {
  const auto motions = region_motions(phantom(), {});
  ASSERT_EQ(motions.size(), phantom().regions.size());
  for (const Pose& m : motions) expect_pose_near(m, Pose{});
}

TEST(RegionMotions, PhantomHipFlexionMovesTheFemurAsJointMotion) {
  const PatientModel& m = phantom();
  const auto motions = region_motions(m, {{"hip_flexion_r", 30 * kDeg}});
  ASSERT_EQ(motions.size(), 2u);
  ASSERT_EQ(m.regions[0].name, "pelvis");
  ASSERT_EQ(m.regions[1].name, "femur_r");
  expect_pose_near(motions[0], Pose{});  // root

  const Joint& hip = *m.find_joint("hip_r");
  const std::vector<double> q{30 * kDeg, 0.0, 0.0};
  const Pose expected = joint_motion(hip, q);
  expect_pose_near(motions[1], expected);

  // A femur landmark (the lateral condyle marker) moves as the joint motion moves it, about
  // the hip centre; the hip centre stays.
  const Eigen::Vector3d rest = landmark(m.regions[1], "RFCL").position;
  const Eigen::Vector3d moved = motions[1] * rest;
  EXPECT_NEAR((moved - expected * rest).norm(), 0.0, 1e-12);
  EXPECT_GT((moved - rest).norm(), 0.05);  // ~0.4 m from the hip, 30 degrees
  EXPECT_NEAR(((moved - hip.centre).norm() - (rest - hip.centre).norm()), 0.0, 1e-12);
  EXPECT_NEAR((motions[1] * hip.centre - hip.centre).norm(), 0.0, 1e-12);
  // Flexion (about -y) brings the knee forward (+x anterior).
  EXPECT_GT(moved.x(), rest.x());
}

TEST(RegionMotions, UnknownCoordinatesAreIgnoredAndMissingOnesTakeTheirRestValue) {
  PatientModel m = phantom();
  Joint& hip = m.joints.front();
  hip.coordinates[1].rest_value = 5 * kDeg;
  const auto motions = region_motions(m, {{"hip_flexion_r", 20 * kDeg}, {"xRotation", 1.0}, {"pelvis_tx", 2.0}});
  const std::vector<double> q{20 * kDeg, 5 * kDeg, 0.0};
  expect_pose_near(motions[1], joint_motion(hip, q));
}

// pelvis -> femur_r -> tibia_r -> foot_r, listed out of order: each child composes its
// parent's motion with its own joint motion.
TEST(RegionMotions, AChainComposes) {
  PatientModel m = phantom();
  const Eigen::Vector3d knee(0.0, -0.08, 0.5);
  const Eigen::Vector3d ankle(0.0, -0.08, 0.1);
  m.regions.insert(m.regions.begin(), Region{.name = "foot_r", .parent = "tibia_r"});
  m.regions.push_back(Region{.name = "tibia_r", .parent = "femur_r"});
  m.joints.push_back({.name = "knee_r",
                      .kind = JointKind::hinge,
                      .parent_region = "femur_r",
                      .child_region = "tibia_r",
                      .centre = knee,
                      .coordinates = {{.name = "knee_angle_r", .axis = Eigen::Vector3d::UnitY()}}});
  m.joints.push_back(
      {.name = "ankle_r",
       .kind = JointKind::hinge,
       .parent_region = "tibia_r",
       .child_region = "foot_r",
       .centre = ankle,
       .coordinates = {{.name = "ankle_angle_r", .axis = Eigen::Vector3d::UnitY(), .rest_value = 10 * kDeg}}});
  const std::map<std::string, double> q{{"hip_flexion_r", 30 * kDeg},
                                        {"hip_adduction_r", -5 * kDeg},
                                        {"knee_angle_r", 40 * kDeg},
                                        {"ankle_angle_r", -15 * kDeg}};
  const auto motions = region_motions(m, q);
  ASSERT_EQ(motions.size(), 4u);  // foot_r, pelvis, femur_r, tibia_r

  const Pose hip = joint_motion(*m.find_joint("hip_r"), std::vector<double>{30 * kDeg, -5 * kDeg, 0.0});
  const Pose knee_motion = joint_motion(*m.find_joint("knee_r"), std::vector<double>{40 * kDeg});
  const Pose ankle_motion = joint_motion(*m.find_joint("ankle_r"), std::vector<double>{-15 * kDeg});
  expect_pose_near(motions[1], Pose{});
  expect_pose_near(motions[2], hip);
  expect_pose_near(motions[3], hip * knee_motion);
  expect_pose_near(motions[0], hip * knee_motion * ankle_motion);

  // The knee centre moves with the femur only; the ankle centre with femur and tibia.
  EXPECT_NEAR((motions[3] * knee - hip * knee).norm(), 0.0, 1e-12);
  EXPECT_NEAR((motions[0] * ankle - motions[3] * ankle).norm(), 0.0, 1e-12);
  // The ankle's rest value is 10 degrees: at 10 degrees the foot moves with the tibia.
  auto at_rest = q;
  at_rest["ankle_angle_r"] = 10 * kDeg;
  const auto rest_motions = region_motions(m, at_rest);
  expect_pose_near(rest_motions[0], rest_motions[3]);
}

TEST(RegionMotions, AWeldOrAMissingJointMovesWithTheParent) {
  PatientModel m = phantom();
  m.regions.push_back(Region{.name = "patella_r", .parent = "femur_r"});
  m.regions.push_back(Region{.name = "marker_plate", .parent = "femur_r"});
  m.joints.push_back({.name = "patella_weld",
                      .kind = JointKind::weld,
                      .parent_region = "femur_r",
                      .child_region = "patella_r",
                      .coordinates = {{.name = "dummy"}}});
  const auto motions = region_motions(m, {{"hip_flexion_r", 30 * kDeg}, {"dummy", 1.0}});
  expect_pose_near(motions[2], motions[1]);
  expect_pose_near(motions[3], motions[1]);
}

TEST(RegionMotions, RejectsBrokenTreesAndNonFiniteValues) {
  {
    PatientModel m = phantom();
    m.regions[1].parent = "nowhere";
    try {
      region_motions(m, {});
      FAIL() << "no throw";
    } catch (const ModelError& e) {
      EXPECT_NE(std::string(e.what()).find("nowhere"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("femur_r"), std::string::npos) << e.what();
    }
  }
  {
    PatientModel m = phantom();
    m.regions[0].parent = "femur_r";  // pelvis <-> femur
    EXPECT_THROW(region_motions(m, {}), ModelError);
  }
  {
    PatientModel m = phantom();
    m.regions[1].parent = "femur_r";  // itself
    EXPECT_THROW(region_motions(m, {}), ModelError);
  }
  {
    PatientModel m = phantom();
    m.regions.push_back(Region{.name = "other"});
    m.joints.front().parent_region = "other";  // the joint disagrees with the tree
    EXPECT_THROW(region_motions(m, {}), ModelError);
  }
  EXPECT_THROW(region_motions(phantom(), {{"hip_flexion_r", std::numeric_limits<double>::quiet_NaN()}}), ModelError);
}

}  // namespace
