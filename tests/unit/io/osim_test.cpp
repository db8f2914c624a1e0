// The .osim reader on the two real models: LHDL_hip_r.osim (OpenSim 3.x, Latin-1 byte,
// backslash mesh paths) and gait2392 subject01_simbody.osim (OpenSim 4.x).
#include <io/osim.hpp>

#include "model_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace msk::io {
namespace {

using model_test::count;
using osim::FunctionType;
using osim::MotionType;
using osim::PathPointType;
using osim::Vec3;

constexpr const char* kLhdl = "lhdl-hip/LHDL_hip_r.osim";
constexpr const char* kGait = "gait2392-subject01/subject01_simbody.osim";

void expect_vec(const Vec3& actual, const Vec3& expected, double tol = 1e-12) {
  EXPECT_LE((actual - expected).norm(), tol) << actual.transpose() << " vs " << expected.transpose();
}

TEST(OsimLhdl, ModelBodiesAndText) {
  MSK_REQUIRE_DATA(path, kLhdl);
  const OsimModel m = read_osim(path);
  EXPECT_EQ(m.name, "LHDL_hip_model_v2.1");
  EXPECT_EQ(m.document_version, 30000);
  // The credits' Latin-1 0xE9 becomes UTF-8 "é".
  EXPECT_NE(m.credits.find("Universit\xC3\xA9 Libre de Bruxelles"), std::string::npos) << m.credits;
  expect_vec(m.gravity, Vec3(0, -9.80665, 0));
  EXPECT_EQ(m.ground.name, "ground");
  ASSERT_EQ(m.bodies.size(), 2U);
  EXPECT_EQ(m.bodies[0].name, "pelvis");
  EXPECT_EQ(m.bodies[1].name, "femur_r");
  const osim::Body& pelvis = m.bodies[0];
  EXPECT_DOUBLE_EQ(pelvis.mass, 13.0926760095466);
  expect_vec(pelvis.mass_center, Vec3(0.237777, 0.250863, -0.371124));
  EXPECT_DOUBLE_EQ(pelvis.inertia[0], 0.0979183293531357);
  EXPECT_DOUBLE_EQ(pelvis.inertia[5], -0.00329966397463016);
  EXPECT_DOUBLE_EQ(pelvis.inertia_matrix()(2, 1), -0.00329966397463016);
  for (const auto* b : {&m.ground, &m.bodies[0], &m.bodies[1]}) EXPECT_TRUE(b->wrap_objects.empty()) << b->name;
  ASSERT_EQ(pelvis.attached_geometry.size(), 1U);
  EXPECT_EQ(pelvis.attached_geometry[0].mesh_file, "./geometry/LHDL_pelvis.vtp");
  EXPECT_EQ(pelvis.attached_geometry[0].name, "pelvis_geom_1");
  expect_vec(pelvis.attached_geometry[0].scale_factors, Vec3::Constant(0.001));
  expect_vec(pelvis.attached_geometry[0].translation, Vec3::Zero());
  ASSERT_EQ(m.bodies[1].attached_geometry.size(), 1U);
  EXPECT_EQ(m.bodies[1].attached_geometry[0].mesh_file, "./geometry/LHDL_femur_r.vtp");
  expect_vec(m.bodies[1].attached_geometry[0].scale_factors, Vec3::Constant(0.001));
}

TEST(OsimLhdl, JointsAndCoordinates) {
  MSK_REQUIRE_DATA(path, kLhdl);
  const OsimModel m = read_osim(path);
  ASSERT_EQ(m.joints.size(), 2U);
  const osim::Joint& free = m.joints[0];
  EXPECT_EQ(free.name, "ground_pelvis");
  EXPECT_EQ(free.type, "CustomJoint");
  EXPECT_EQ(free.parent_body, "ground");
  EXPECT_EQ(free.child_body, "pelvis");
  expect_vec(free.location_in_child, Vec3(0.238855, 0.180177, -0.357605));
  expect_vec(free.orientation_in_child, Vec3(-2.77372, -1.56193, 1.80849));
  ASSERT_EQ(free.coordinates.size(), 6U);
  EXPECT_EQ(free.coordinates[3].name, "pelvis_tx");
  EXPECT_EQ(free.coordinates[3].motion_type, MotionType::translational);
  EXPECT_EQ(free.coordinates[0].motion_type, MotionType::rotational);
  EXPECT_DOUBLE_EQ(free.coordinates[3].range[1], 2.5);
  for (std::size_t k = 0; k < 6; ++k) {
    ASSERT_EQ(free.spatial_transform[k].coordinates.size(), 1U);
    EXPECT_EQ(free.spatial_transform[k].coordinates[0], free.coordinates[k].name);
    EXPECT_EQ(free.spatial_transform[k].function.type, FunctionType::linear_function);
  }

  const osim::Joint* hip = m.find_joint("hip_r");
  ASSERT_NE(hip, nullptr);
  EXPECT_EQ(hip->parent_body, "pelvis");
  EXPECT_EQ(hip->child_body, "femur_r");
  EXPECT_EQ(m.joint_of_child("femur_r"), hip);
  ASSERT_EQ(hip->coordinates.size(), 3U);
  const char* names[] = {"hip_flexion_r", "hip_adduction_r", "hip_rotation_r"};
  const Vec3 axes[] = {Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY()};  // flexion Z, adduction X, rotation Y
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(hip->coordinates[k].name, names[k]);
    EXPECT_EQ(hip->spatial_transform[k].coordinates, std::vector<std::string>{names[k]});
    expect_vec(hip->spatial_transform[k].axis, axes[k]);
    EXPECT_EQ(hip->spatial_transform[k].function.coefficients, (std::vector<double>{1.0, 0.0}));
    EXPECT_TRUE(hip->spatial_transform[k + 3].coordinates.empty());
    EXPECT_EQ(hip->spatial_transform[k + 3].function.type, FunctionType::constant);
    EXPECT_EQ(hip->spatial_transform[k + 3].function.value, 0.0);
  }
  EXPECT_DOUBLE_EQ(hip->coordinates[0].range[0], -0.174532925199433);
  EXPECT_DOUBLE_EQ(hip->coordinates[0].range[1], 1.5707963267949);
  EXPECT_EQ(m.coordinate_count(), 9U);
  // The hip is centred at the HJC: the joint frame in the pelvis sits at the R_HJC marker.
  const osim::Marker* hjc = m.find_marker("R_HJC");
  ASSERT_NE(hjc, nullptr);
  expect_vec(hip->location_in_parent, hjc->location, 1e-9);
  expect_vec(hip->location_in_child, hjc->location, 2e-6);
}

TEST(OsimLhdl, MusclesAndMarkers) {
  MSK_REQUIRE_DATA(path, kLhdl);
  const OsimModel m = read_osim(path);
  const std::vector<std::pair<std::string, std::size_t>> expected{
      {"glut_max1_r", 4}, {"glut_max2_r", 4}, {"glut_max3_r", 4}, {"glut_med1_r", 2},
      {"glut_med2_r", 2}, {"glut_med3_r", 2}, {"psoas_r", 5},     {"iliacus_r", 5}};
  ASSERT_EQ(m.muscles.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const osim::Muscle& muscle = m.muscles[i];
    EXPECT_EQ(muscle.name, expected[i].first);
    EXPECT_EQ(muscle.type, "Thelen2003Muscle");
    EXPECT_EQ(muscle.path_points.size(), expected[i].second) << muscle.name;
    EXPECT_TRUE(muscle.path_wraps.empty());
    EXPECT_EQ(muscle.max_isometric_force, 1000.0);
    EXPECT_EQ(muscle.optimal_fiber_length, 0.1);
    EXPECT_EQ(muscle.tendon_slack_length, 0.2);
    EXPECT_EQ(muscle.path_points.front().body, "pelvis");
    EXPECT_EQ(muscle.path_points.back().body, "femur_r");
    const bool conditional = muscle.name == "psoas_r" || muscle.name == "iliacus_r";
    for (std::size_t k = 0; k < muscle.path_points.size(); ++k) {
      const bool is_conditional = muscle.path_points[k].type == PathPointType::conditional_path_point;
      EXPECT_EQ(is_conditional, conditional && k == 2) << muscle.name << " point " << k;
    }
  }
  const osim::PathPoint& psoas_via = m.find_muscle("psoas_r")->path_points[2];
  EXPECT_EQ(psoas_via.coordinate, "hip_flexion_r");
  EXPECT_EQ(psoas_via.range[0], -3.14159);
  EXPECT_EQ(psoas_via.range[1], 0.698132);
  expect_vec(psoas_via.location, Vec3(0.162508, 0.220448, -0.443279));
  const osim::PathPoint& iliacus_via = m.find_muscle("iliacus_r")->path_points[2];
  EXPECT_EQ(iliacus_via.coordinate, "hip_flexion_r");
  EXPECT_EQ(iliacus_via.range[1], 0.942478);
  EXPECT_EQ(iliacus_via.body, "pelvis");

  const std::vector<std::pair<std::string, std::string>> markers{
      {"L_ASIS", "pelvis"},     {"R_ASIS", "pelvis"},    {"R_PSIS", "pelvis"}, {"L_PSIS", "pelvis"},
      {"R_Med_Epi", "femur_r"}, {"R_Lat_Epi", "femur_r"}, {"R_HJC", "femur_r"}};
  ASSERT_EQ(m.markers.size(), markers.size());
  for (std::size_t i = 0; i < markers.size(); ++i) {
    EXPECT_EQ(m.markers[i].name, markers[i].first);
    EXPECT_EQ(m.markers[i].body, markers[i].second);
  }
  expect_vec(m.find_marker("R_Med_Epi")->location, Vec3(0.163134, 0.279814, -0.830502));
}

TEST(OsimGait, CountsMatchAnIndependentScanOfTheText) {
  MSK_REQUIRE_DATA(path, kGait);
  const std::string text = model_test::slurp(path);
  const OsimModel m = read_osim(path);
  EXPECT_EQ(m.document_version, 40000);
  EXPECT_EQ(m.bodies.size(), count(text, "<Body name="));
  EXPECT_EQ(m.bodies.size(), 12U);
  EXPECT_EQ(m.coordinate_count(), count(text, "<Coordinate name="));
  EXPECT_EQ(m.coordinate_count(), 23U);
  EXPECT_EQ(m.muscles.size(), count(text, "<Thelen2003Muscle name="));
  EXPECT_EQ(m.muscles.size(), 92U);
  EXPECT_EQ(m.markers.size(), count(text, "<Marker name="));
  EXPECT_EQ(m.markers.size(), 39U);
  EXPECT_EQ(m.joints.size(), count(text, "<CustomJoint name="));
  std::size_t points = 0;
  std::size_t conditional = 0;
  std::size_t moving = 0;
  for (const auto& muscle : m.muscles) {
    for (const auto& p : muscle.path_points) {
      ++points;
      conditional += p.type == PathPointType::conditional_path_point ? 1 : 0;
      moving += p.type == PathPointType::moving_path_point ? 1 : 0;
    }
  }
  EXPECT_EQ(points, count(text, "<PathPoint name=") + count(text, "<ConditionalPathPoint name=") +
                        count(text, "<MovingPathPoint name="));
  EXPECT_EQ(conditional, count(text, "<ConditionalPathPoint name="));
  EXPECT_EQ(moving, count(text, "<MovingPathPoint name="));
  EXPECT_GE(conditional, 1U);
  EXPECT_GE(moving, 1U);
  for (const auto& b : m.bodies) EXPECT_TRUE(b.wrap_objects.empty()) << b.name;
}

TEST(OsimGait, FramesFunctionsAndMovingPoints) {
  MSK_REQUIRE_DATA(path, kGait);
  const OsimModel m = read_osim(path);
  EXPECT_EQ(m.ground.name, "ground");
  ASSERT_EQ(m.ground.attached_geometry.size(), 1U);
  EXPECT_EQ(m.ground.attached_geometry[0].mesh_file, "treadmill.vtp");
  const osim::Body* pelvis = m.find_body("pelvis");
  ASSERT_NE(pelvis, nullptr);
  ASSERT_EQ(pelvis->attached_geometry.size(), 3U);
  EXPECT_EQ(pelvis->attached_geometry[1].mesh_file, "pelvis.vtp");
  expect_vec(pelvis->attached_geometry[1].scale_factors, Vec3::Constant(1.02458));
  EXPECT_DOUBLE_EQ(pelvis->inertia[1], 0.088314199999999995);

  const osim::Joint* hip = m.find_joint("hip_r");
  ASSERT_NE(hip, nullptr);
  EXPECT_EQ(hip->parent_body, "pelvis");  // socket_parent_frame pelvis_offset → /bodyset/pelvis
  EXPECT_EQ(hip->child_body, "femur_r");
  expect_vec(hip->location_in_parent, Vec3(-0.072437600000000005, -0.067724500000000007, 0.085552199999999995));
  EXPECT_EQ(hip->spatial_transform[3].function.scale, 1.02457704);  // MultiplierFunction folded
  EXPECT_EQ(m.find_joint("ground_pelvis")->parent_body, "ground");
  EXPECT_DOUBLE_EQ(m.find_coordinate("pelvis_ty")->default_value, 1.0149999999999999);
  EXPECT_EQ(m.find_coordinate("pelvis_ty")->motion_type, MotionType::translational);

  const osim::Joint* knee = m.find_joint("knee_r");
  ASSERT_NE(knee, nullptr);
  EXPECT_EQ(m.find_coordinate("knee_angle_r")->motion_type, MotionType::rotational);
  const osim::Function& tx = knee->spatial_transform[3].function;
  EXPECT_EQ(tx.type, FunctionType::simm_spline);
  EXPECT_EQ(tx.x.size(), 12U);
  EXPECT_EQ(tx.y.front(), -0.0032);
  EXPECT_EQ(tx.scale, 1.14724);
  EXPECT_EQ(knee->spatial_transform[3].coordinates, std::vector<std::string>{"knee_angle_r"});

  const osim::Muscle* rect_fem = m.find_muscle("rect_fem_r");
  ASSERT_NE(rect_fem, nullptr);
  const auto moving = std::find_if(rect_fem->path_points.begin(), rect_fem->path_points.end(),
                                   [](const auto& p) { return p.type == PathPointType::moving_path_point; });
  ASSERT_NE(moving, rect_fem->path_points.end());
  EXPECT_EQ(moving->name, "rect_fem_r-P3");
  EXPECT_EQ(moving->body, "tibia_r");
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(moving->moving_coordinates[k], "knee_angle_r");
    ASSERT_TRUE(moving->location_functions[k].has_value());
    EXPECT_EQ(moving->location_functions[k]->type, FunctionType::simm_spline);
    EXPECT_EQ(moving->location_functions[k]->scale, 0.98852300000000004);
  }
  EXPECT_EQ(moving->location_functions[0]->x.size(), 17U);
  EXPECT_EQ(moving->location_functions[2]->y, (std::vector<double>{0.0014, 0.0014}));
  const osim::PathPoint& conditional = rect_fem->path_points[1];
  EXPECT_EQ(conditional.type, PathPointType::conditional_path_point);
  EXPECT_EQ(conditional.coordinate, "knee_angle_r");
  EXPECT_EQ(conditional.range[0], -2.6179938800000002);
  EXPECT_EQ(conditional.body, "femur_r");
  const osim::Marker* asis = m.find_marker("R.ASIS");
  ASSERT_NE(asis, nullptr);
  EXPECT_EQ(asis->body, "pelvis");
  expect_vec(asis->location, Vec3(0.023421480000000001, 0.036283040000000003, 0.13084011000000001));
}

}  // namespace
}  // namespace msk::io
