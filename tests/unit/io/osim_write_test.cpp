// The .osim writer: read → write (4.x) → read round trips on both real models and on a
// synthetic model using every class the writer knows; what it refuses.
#include <io/osim.hpp>

#include "model_test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

namespace msk::io {
namespace {

using osim::Function;
using osim::FunctionType;
using osim::PathPointType;
using osim::Vec3;

OsimModel round_trip(const OsimModel& m, const OsimWriteOptions& options = {}) {
  const std::string text = format_osim(m, options);
  return parse_osim(model_test::bytes_of(text), "round-trip.osim");
}

// What reading back a written model gives: a 4.x document with Millard muscles.
OsimModel as_written(OsimModel m) {
  m.document_version = 40000;
  for (auto& muscle : m.muscles) muscle.type = "Millard2012EquilibriumMuscle";
  return m;
}

void expect_same(const OsimModel& back, const OsimModel& expected) {
  EXPECT_EQ(back.name, expected.name);
  EXPECT_EQ(back.credits, expected.credits);
  EXPECT_TRUE(back.ground == expected.ground);
  ASSERT_EQ(back.bodies.size(), expected.bodies.size());
  for (std::size_t i = 0; i < back.bodies.size(); ++i)
    EXPECT_TRUE(back.bodies[i] == expected.bodies[i]) << expected.bodies[i].name;
  ASSERT_EQ(back.joints.size(), expected.joints.size());
  for (std::size_t i = 0; i < back.joints.size(); ++i)
    EXPECT_TRUE(back.joints[i] == expected.joints[i]) << expected.joints[i].name;
  ASSERT_EQ(back.muscles.size(), expected.muscles.size());
  for (std::size_t i = 0; i < back.muscles.size(); ++i) {
    EXPECT_TRUE(back.muscles[i] == expected.muscles[i]) << expected.muscles[i].name;
  }
  EXPECT_TRUE(back.markers == expected.markers);
  EXPECT_TRUE(back == expected);
}

TEST(OsimWrite, LhdlRoundTrip) {
  MSK_REQUIRE_DATA(path, "lhdl-hip/LHDL_hip_r.osim");
  const OsimModel m = read_osim(path);
  OsimModel expected = as_written(m);
  // psoas_r has two points named "default": the second gets its position appended.
  osim::Muscle& psoas = expected.muscles[6];
  ASSERT_EQ(psoas.path_points[3].name, "default");
  psoas.path_points[3].name = "default_4";
  expect_same(round_trip(m), expected);
  const std::string text = format_osim(m);
  EXPECT_EQ(text.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<OpenSimDocument Version=\"40000\">", 0), 0U);

  const auto file = std::filesystem::temp_directory_path() / ("msk_osim_write_" + std::to_string(::getpid()) + ".osim");
  write_osim(file, m);
  const OsimModel from_file = read_osim(file);
  std::filesystem::remove(file);
  EXPECT_TRUE(from_file == round_trip(m));
}

TEST(OsimWrite, GaitRoundTrip) {
  MSK_REQUIRE_DATA(path, "gait2392-subject01/subject01_simbody.osim");
  const OsimModel m = read_osim(path);
  expect_same(round_trip(m), as_written(m));
}

TEST(OsimWrite, CoordinateCouplersRoundTripAndOtherConstraintsAreRefused) {
  MSK_REQUIRE_DATA(path, "gait2392-subject01/subject01_simbody.osim");
  OsimModel m = read_osim(path);
  m.constraints.push_back({.name = "trunk",
                           .class_name = "CoordinateCouplerConstraint",
                           .independent_coordinates = {"pelvis_rotation"},
                           .dependent_coordinate = "lumbar_rotation",
                           .function = {.type = FunctionType::simm_spline, .x = {-1, 0, 1}, .y = {0.5, 0, -0.5}},
                           .scale_factor = 0.5});
  m.constraints.push_back({.name = "off",
                           .class_name = "CoordinateCouplerConstraint",
                           .enforced = false,
                           .independent_coordinates = {"hip_flexion_r"},
                           .dependent_coordinate = "hip_flexion_l",
                           .function = {.type = FunctionType::linear_function, .coefficients = {-1, 0}}});
  expect_same(round_trip(m), as_written(m));
  m.constraints.push_back({.name = "hand", .class_name = "WeldConstraint"});
  try {
    (void)format_osim(m);
    FAIL() << "a WeldConstraint was written";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write constraint class 'WeldConstraint'"), std::string::npos)
        << e.what();
  }
}

TEST(OsimWrite, PathActuators) {
  MSK_REQUIRE_DATA(path, "lhdl-hip/LHDL_hip_r.osim");
  OsimModel m = read_osim(path);
  m.muscles[0].max_isometric_force = 1234.5;
  const OsimModel back = round_trip(m, {.muscle_class = OsimMuscleClass::path_actuator});
  ASSERT_EQ(back.muscles.size(), 8U);
  EXPECT_EQ(back.muscles[0].type, "PathActuator");
  EXPECT_EQ(back.muscles[0].max_isometric_force, 1234.5);
  EXPECT_TRUE(back.muscles[0].path_points == m.muscles[0].path_points);
}

osim::WrapObject wrap(std::string name, osim::WrapObjectType type) {
  osim::WrapObject w{.name = std::move(name),
                     .type = type,
                     .xyz_body_rotation = {0.1, -0.2, 0.3},
                     .translation = {0.01, 0.02, -0.03},
                     .quadrant = "-y",
                     .active = false};
  w.radius = 0.025;
  w.length = 0.1;
  w.dimensions = {0.03, 0.04, 0.05};
  w.inner_radius = 0.01;
  w.outer_radius = 0.04;
  if (type != osim::WrapObjectType::wrap_cylinder) w.length = 0.0;
  if (type != osim::WrapObjectType::wrap_sphere && type != osim::WrapObjectType::wrap_cylinder) w.radius = 0.0;
  if (type != osim::WrapObjectType::wrap_ellipsoid) w.dimensions.setZero();
  if (type != osim::WrapObjectType::wrap_torus) w.inner_radius = w.outer_radius = 0.0;
  return w;
}

Function spline(FunctionType type, double scale = 1.0) {
  return {.type = type, .x = {-1.0, 0.0, 1.5}, .y = {0.1, 0.2, 0.05}, .scale = scale};
}

OsimModel synthetic() {
  OsimModel m;
  m.name = "synthetic";
  m.credits = "caf\xC3\xA9 <&> \"quoted\"";
  osim::Body a{.name = "a", .mass = 2.0, .mass_center = {0.1, 0.2, 0.3}, .inertia = {1, 2, 3, 0.1, 0.2, 0.3}};
  a.attached_geometry = {
      {.name = "a_mesh", .mesh_file = "bones/a.vtp", .scale_factors = Vec3::Constant(0.001)},
      {.name = "a_shifted", .mesh_file = "a2.stl", .orientation = {0.1, 0.2, 0.3}, .translation = {0.01, 0.02, 0.03}}};
  a.wrap_objects = {wrap("ball", osim::WrapObjectType::wrap_sphere), wrap("drum", osim::WrapObjectType::wrap_cylinder),
                    wrap("egg", osim::WrapObjectType::wrap_ellipsoid), wrap("ring", osim::WrapObjectType::wrap_torus)};
  m.bodies = {a, {.name = "b", .mass = 1.0}, {.name = "c", .mass = 0.5}};
  osim::Joint pin{.name = "pin",
                  .type = "PinJoint",
                  .parent_body = "ground",
                  .child_body = "a",
                  .location_in_parent = {0, 1, 0},
                  .orientation_in_parent = {0.5, 0, 0},
                  .location_in_child = {0, -0.1, 0},
                  .orientation_in_child = {0, 0, -0.25}};
  pin.coordinates = {{.name = "q_pin", .default_value = 0.2, .range = {-1, 1}, .clamped = true, .locked = true}};
  osim::Joint custom{.name = "custom", .type = "CustomJoint", .parent_body = "a", .child_body = "b"};
  custom.coordinates = {{.name = "q_rot"}, {.name = "q_slide", .motion_type = osim::MotionType::translational}};
  custom.spatial_transform[0] = {
      {"q_rot"}, Vec3::UnitZ(), {.type = FunctionType::linear_function, .coefficients = {2, 0.5}}};
  custom.spatial_transform[1] = {{}, Vec3::UnitX(), {.type = FunctionType::constant, .value = 0.1, .scale = 3.0}};
  custom.spatial_transform[2] = {
      {"q_rot"}, Vec3::UnitY(), {.type = FunctionType::polynomial_function, .coefficients = {1, 0, -2}}};
  custom.spatial_transform[3] = {{"q_slide"}, Vec3::UnitX(), spline(FunctionType::simm_spline, 2.0)};
  custom.spatial_transform[4] = {{"q_slide"}, Vec3::UnitY(), spline(FunctionType::natural_cubic_spline)};
  custom.spatial_transform[5] = {{"q_slide"}, Vec3::UnitZ(), spline(FunctionType::piecewise_linear_function)};
  m.joints = {pin, custom, {.name = "weld", .type = "WeldJoint", .parent_body = "b", .child_body = "c"}};
  m.markers = {{.name = "on_ground", .body = "ground", .location = {1, 2, 3}, .fixed = true},
               {.name = "on_c", .body = "c", .location = {0.1, 0, 0}}};
  osim::Muscle muscle{.name = "m1",
                      .max_isometric_force = 500,
                      .optimal_fiber_length = 0.08,
                      .tendon_slack_length = 0.3,
                      .pennation_angle_at_optimal = 0.2};
  osim::PathPoint moving{.name = "p3", .type = PathPointType::moving_path_point, .body = "b"};
  moving.moving_coordinates = {"q_rot", "q_rot", "q_slide"};
  moving.location_functions = {spline(FunctionType::simm_spline, 0.5), Function{.value = 0.02},
                               spline(FunctionType::piecewise_constant_function)};
  muscle.path_points = {{.name = "p1", .body = "a", .location = {0.01, 0.02, 0.03}},
                        {.name = "p2",
                         .type = PathPointType::conditional_path_point,
                         .body = "b",
                         .location = {0.04, 0.05, 0.06},
                         .coordinate = "q_rot",
                         .range = {-0.5, 0.7}},
                        moving};
  muscle.path_wraps = {{.wrap_object = "drum", .method = "midpoint", .range = {1, 2}}, {.wrap_object = "egg"}};
  m.muscles = {muscle};
  return m;
}

TEST(OsimWrite, SyntheticRoundTripCoversEveryWrittenClass) {
  expect_same(round_trip(synthetic()), as_written(synthetic()));
}

TEST(OsimWrite, RefusesInconsistentModels) {
  const auto refuses = [](OsimModel m) { EXPECT_THROW((void)format_osim(m), std::invalid_argument); };
  OsimModel m = synthetic();
  m.markers[0].body = "nowhere";
  refuses(m);
  m = synthetic();
  m.muscles[0].path_points[1].coordinate = "no_such_coordinate";
  refuses(m);
  m = synthetic();
  m.joints[1].spatial_transform[0].function = {.type = FunctionType::unsupported, .class_name = "Sine"};
  refuses(m);
  m = synthetic();
  m.bodies[1].name = "a";
  refuses(m);
  m = synthetic();
  m.muscles[0].path_wraps[0].wrap_object = "missing";
  refuses(m);
  EXPECT_THROW(write_osim("/nonexistent-dir/x.osim", synthetic()), IoError);
}

TEST(OsimRead, FoldsOffsetFramesIntoBodyLocations) {
  const std::string text = R"(<?xml version="1.0" encoding="UTF-8"?>
<OpenSimDocument Version="40000"><Model name="frames">
 <Ground name="ground"/>
 <BodySet><objects><Body name="a"><mass>1</mass>
   <components><PhysicalOffsetFrame name="f"><socket_parent>/bodyset/a</socket_parent>
     <translation>1 0 0</translation><orientation>0 0 1.5707963267948966</orientation></PhysicalOffsetFrame></components>
 </Body></objects></BodySet>
 <JointSet><objects><PinJoint name="j"><socket_parent_frame>/ground</socket_parent_frame>
   <socket_child_frame>a_offset</socket_child_frame><coordinates><Coordinate name="q"/></coordinates>
   <frames><PhysicalOffsetFrame name="a_offset"><socket_parent>/bodyset/a/f</socket_parent>
     <translation>0 2 0</translation></PhysicalOffsetFrame></frames></PinJoint></objects></JointSet>
 <MarkerSet><objects><Marker name="m"><socket_parent_frame>/bodyset/a/f</socket_parent_frame>
   <location>1 0 0</location></Marker></objects></MarkerSet>
</Model></OpenSimDocument>)";
  const OsimModel m = parse_osim(model_test::bytes_of(text), "frames.osim");
  ASSERT_EQ(m.markers.size(), 1U);
  EXPECT_EQ(m.markers[0].body, "a");
  EXPECT_LE((m.markers[0].location - Vec3(1, 1, 0)).norm(), 1e-12);
  ASSERT_EQ(m.joints.size(), 1U);
  EXPECT_EQ(m.joints[0].child_body, "a");  // a_offset → f → a: translation (1,0,0) + Rz(90°)(0,2,0)
  EXPECT_LE((m.joints[0].location_in_child - Vec3(-1, 0, 0)).norm(), 1e-12);
  EXPECT_NEAR(m.joints[0].orientation_in_child.z(), 1.5707963267948966, 1e-12);
  EXPECT_EQ(m.joints[0].coordinates[0].motion_type, osim::MotionType::rotational);
}

}  // namespace
}  // namespace msk::io
