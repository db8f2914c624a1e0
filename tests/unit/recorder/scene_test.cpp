// SceneBuilder: a small model (two muscles, a bone on the pelvis, the mesh of muscle m2) and one
// frame of every stream it draws, fed as plain CDR, give the Foxglove messages decoded here
// with the generated scene types: the bone locked to its region's frame, the deformed muscle
// with its part's triangles, one line list per fibre coloured by strain, a ball per valid
// marker, one line per line of action, region poses as world -> region transforms with the
// quaternion reordered (w x y z on the wire, x y z w in Foxglove), and the plot series with
// the frame index and latency. A deformed mesh before its part draws nothing; bytes that are
// not the type throw CdrError; BagWriter with foxglove_scene counts such samples, names the
// first one's topic and still records the sample.
#include <recorder/bag_writer.hpp>
#include <recorder/scene.hpp>

#include <cdr/stream.hpp>
#include <scene/cdr.hpp>
#include <wire/cdr.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "recorder/recorder_test_support.hpp"
#include "support/temp_dir.hpp"

namespace {

namespace fx = msk::scene;
namespace w = msk::wire;
using msk::cdr::CdrError;
using msk::recorder::SceneBuilder;
using msk::recorder::SceneMessage;

constexpr size_t kSceneChannel = 0, kTransformsChannel = 1, kSeriesChannel = 2;
constexpr int64_t kModelNs = 1'700'000'000'000'000'000;   // when the model samples arrive
constexpr int64_t kSourceNs = 1'700'000'001'250'000'000;  // the frame's source stamp
constexpr int64_t kReceiveNs = kSourceNs + 3'500'000;     // received 3.5 ms later
constexpr uint64_t kFrame = 125;

template <class T>
std::vector<SceneMessage> add(SceneBuilder& scene, std::string_view type, const T& sample,
                              int64_t receive_ns = kReceiveNs) {
  return scene.add(type, msk::cdr::encode(sample), receive_ns);
}

w::FrameHeader frame_header() { return {.frame_index = kFrame, .source_stamp_ns = kSourceNs, .model_revision = 3}; }

fx::Time time_of(int64_t ns) {
  return {static_cast<uint32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000)};
}

/// The one entity of a scene-channel message, whose key is the entity's id.
fx::SceneEntity entity_of(const SceneMessage& m) {
  EXPECT_EQ(m.channel, kSceneChannel);
  const auto u = msk::cdr::decode<fx::SceneUpdate>(m.cdr);
  EXPECT_TRUE(u.deletions.empty());
  EXPECT_EQ(u.entities.size(), 1u);
  if (u.entities.empty()) return {};
  EXPECT_EQ(m.key, u.entities.front().id);
  return u.entities.front();
}

/// A series-channel message, whose key is "topic instance".
fx::FrameSeries series_of(const SceneMessage& m) {
  EXPECT_EQ(m.channel, kSeriesChannel);
  const auto s = msk::cdr::decode<fx::FrameSeries>(m.cdr);
  EXPECT_EQ(m.key, s.topic + " " + s.instance);
  return s;
}

/// Checks the series of one frame: topic, instance, frame index, latency and values in order.
void expect_series(const SceneMessage& m, const std::string& topic, const std::string& instance,
                   const std::vector<fx::NamedValue>& values) {
  const auto s = series_of(m);
  EXPECT_EQ(s.topic, topic);
  EXPECT_EQ(s.instance, instance);
  EXPECT_EQ(s.frame_index, kFrame);
  EXPECT_DOUBLE_EQ(s.latency_ms, static_cast<double>(kReceiveNs - kSourceNs) / 1e6);
  ASSERT_EQ(s.values.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(s.values[i].name, values[i].name) << "value " << i;
    EXPECT_NEAR(s.values[i].value, values[i].value, 1e-6) << values[i].name;
  }
}

void expect_frame_metadata(const fx::SceneEntity& e) {
  ASSERT_EQ(e.metadata.size(), 1u);
  EXPECT_EQ(e.metadata[0].key, "frame");
  EXPECT_EQ(e.metadata[0].value, std::to_string(kFrame));
  EXPECT_EQ(e.timestamp, time_of(kSourceNs));
  EXPECT_EQ(e.frame_id, "world");
}

fx::Point3 point(float x, float y, float z) { return {x, y, z}; }

void expect_colour_near(const fx::Color& c, double r, double g, double b, double a) {
  EXPECT_NEAR(c.r, r, 1e-9);
  EXPECT_NEAR(c.g, g, 1e-9);
  EXPECT_NEAR(c.b, b, 1e-9);
  EXPECT_NEAR(c.a, a, 1e-9);
}

// ---- the model ----

w::ModelInfo model_info() {
  w::ModelInfo m;
  m.subject = "S01";
  m.revision = 3;
  m.regions = {"pelvis", "femur_r"};
  m.meshes = {"hip_bone_r", "m2_mesh"};
  m.muscles = {"m1", "m2"};
  return m;
}

w::MuscleDefinition muscle_m2() {
  w::MuscleDefinition m;
  m.subject = "S01";
  m.muscle = "m2";
  m.revision = 3;
  m.mesh_part = "m2_mesh";
  m.origin_region = "pelvis";
  m.insertion_region = "femur_r";
  return m;
}

w::MeshPart hip_bone() {
  w::MeshPart p;
  p.subject = "S01";
  p.part = "hip_bone_r";
  p.revision = 3;
  p.kind = w::PartKind::PART_BONE;
  p.region = "pelvis";
  p.vertices = {0, 0, 0, 0.1f, 0, 0, 0, 0.2f, 0};
  p.triangles = {0, 1, 2};
  return p;
}

/// Muscle m2's rest mesh: a quad of two triangles.
w::MeshPart m2_mesh() {
  w::MeshPart p;
  p.subject = "S01";
  p.part = "m2_mesh";
  p.revision = 3;
  p.kind = w::PartKind::PART_MUSCLE;
  p.region = "pelvis";
  p.vertices = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  p.triangles = {0, 1, 2, 0, 2, 3};
  return p;
}

w::DeformedMesh m2_deformed() {
  w::DeformedMesh d;
  d.subject = "S01";
  d.muscle = "m2";
  d.header = frame_header();
  d.vertices = {0, 0, 0.5f, 1, 0, 0.5f, 1, 1.25f, 0.5f, 0, 1.25f, 0.5f};
  d.diagnostics.volume_error_percent = 1.5;
  d.diagnostics.penetrating_vertices = 4;
  return d;
}

/// A builder that has seen the whole model, each model sample checked on the way.
SceneBuilder with_model() {
  SceneBuilder scene;
  EXPECT_TRUE(add(scene, "msk::ModelInfo", model_info(), kModelNs).empty());
  EXPECT_TRUE(add(scene, "msk::MuscleDefinition", muscle_m2(), kModelNs).empty());
  EXPECT_EQ(add(scene, "msk::MeshPart", hip_bone(), kModelNs).size(), 1u);
  EXPECT_TRUE(add(scene, "msk::MeshPart", m2_mesh(), kModelNs).empty()) << "a muscle is drawn deformed";
  return scene;
}

TEST(recorder_scene, ChannelsAreSceneTransformsAndSeries) {
  const auto channels = msk::recorder::scene_channels();
  ASSERT_EQ(channels.size(), 3u);
  EXPECT_EQ(channels[kSceneChannel].topic, "foxglove/scene");
  EXPECT_EQ(channels[kSceneChannel].type_name, "foxglove::SceneUpdate");
  EXPECT_EQ(channels[kTransformsChannel].topic, "foxglove/transforms");
  EXPECT_EQ(channels[kTransformsChannel].type_name, "foxglove::FrameTransforms");
  EXPECT_EQ(channels[kSeriesChannel].topic, "foxglove/series");
  EXPECT_EQ(channels[kSeriesChannel].type_name, "msk::FrameSeries");
  for (const auto& c : channels) {
    EXPECT_NE(c.schema.find("struct"), std::string_view::npos) << c.type_name;
    EXPECT_EQ(msk::recorder::scene_schema(c.type_name), c.schema);
  }
  EXPECT_FALSE(msk::recorder::scene_schema("msk::MeshPart"));
}

TEST(recorder_scene, BoneIsLockedToItsRegionsFrame) {
  SceneBuilder scene;
  const auto out = add(scene, "msk::MeshPart", hip_bone(), kModelNs);
  ASSERT_EQ(out.size(), 1u);
  const auto e = entity_of(out[0]);
  EXPECT_EQ(e.id, "bones/hip_bone_r");
  EXPECT_EQ(e.frame_id, "pelvis");
  EXPECT_TRUE(e.frame_locked);
  EXPECT_EQ(e.timestamp, time_of(kModelNs));
  EXPECT_TRUE(e.metadata.empty()) << "a model sample has no frame";
  ASSERT_EQ(e.triangles.size(), 1u);
  const auto& t = e.triangles[0];
  EXPECT_EQ(t.points, (std::vector{point(0, 0, 0), point(0.1f, 0, 0), point(0, 0.2f, 0)}));
  EXPECT_EQ(t.indices, (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_EQ(t.pose.orientation, (fx::Quaternion{0, 0, 0, 1}));
  expect_colour_near(t.color, 0xe6 / 255.0, 0xdf / 255.0, 0xcc / 255.0, 1);
}

TEST(recorder_scene, DeformedMuscleHasItsPartsTriangles) {
  SceneBuilder scene = with_model();
  const auto out = add(scene, "msk::DeformedMesh", m2_deformed());
  ASSERT_EQ(out.size(), 2u);
  const auto e = entity_of(out[0]);
  EXPECT_EQ(e.id, "muscles/m2");
  EXPECT_FALSE(e.frame_locked);
  expect_frame_metadata(e);
  ASSERT_EQ(e.triangles.size(), 1u);
  const auto& t = e.triangles[0];
  EXPECT_EQ(t.indices, m2_mesh().triangles);
  EXPECT_EQ(t.points,
            (std::vector{point(0, 0, 0.5f), point(1, 0, 0.5f), point(1, 1.25f, 0.5f), point(0, 1.25f, 0.5f)}));
  // m2 is the second muscle of the model: the palette's second colour, see-through.
  expect_colour_near(t.color, 0x00 / 255.0, 0xcc / 255.0, 0x44 / 255.0, 0.6);
  expect_series(out[1], "muscle/mesh", "S01/m2", {{"volume_error_percent", 1.5}, {"penetrating_vertices", 4}});
}

TEST(recorder_scene, DeformedMeshBeforeItsPartDrawsNothing) {
  SceneBuilder scene;
  EXPECT_TRUE(add(scene, "msk::DeformedMesh", m2_deformed()).empty());
  EXPECT_TRUE(add(scene, "msk::MuscleDefinition", muscle_m2(), kModelNs).empty());
  EXPECT_TRUE(add(scene, "msk::DeformedMesh", m2_deformed()).empty()) << "the muscle is known, its mesh part not";
  EXPECT_TRUE(add(scene, "msk::MeshPart", m2_mesh(), kModelNs).empty());
  EXPECT_EQ(add(scene, "msk::DeformedMesh", m2_deformed()).size(), 2u) << "once the part is known it is drawn";
}

TEST(recorder_scene, FibresAreOneLineListEachColouredByStrain) {
  SceneBuilder scene = with_model();
  w::FibreSet f;
  f.subject = "S01";
  f.muscle = "m2";
  f.header = frame_header();
  f.fibre_count = 3;
  f.segment_count = 2;  // 3 points a fibre
  for (int k = 0; k < 3; ++k)
    for (int p = 0; p < 3; ++p) {
      f.points.push_back(static_cast<float>(k));
      f.points.push_back(static_cast<float>(p) * 0.5f);
      f.points.push_back(0.25f);
    }
  f.rest_lengths = {0.1f, 0.1f, 0.1f};
  f.lengths = {0.1f, 0.15f, 0.05f};  // as at rest, lengthened 50 %, shortened 50 %
  const auto out = add(scene, "msk::FibreSet", f);
  ASSERT_EQ(out.size(), 2u);
  const auto e = entity_of(out[0]);
  EXPECT_EQ(e.id, "fibres/m2");
  expect_frame_metadata(e);
  ASSERT_EQ(e.lines.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    SCOPED_TRACE("fibre " + std::to_string(k));
    const auto& l = e.lines[k];
    EXPECT_EQ(l.type, fx::LineType::LINE_LIST);
    EXPECT_EQ(l.indices, (std::vector<uint32_t>{0, 1, 1, 2}));
    const auto x = static_cast<float>(k);
    EXPECT_EQ(l.points, (std::vector{point(x, 0, 0.25f), point(x, 0.5f, 0.25f), point(x, 1, 0.25f)}));
    EXPECT_TRUE(l.scale_invariant);
  }
  // The colour map: white at rest, red past +20 %, blue past -20 %.
  expect_colour_near(e.lines[0].color, 0.97, 0.97, 0.97, 1);
  expect_colour_near(e.lines[1].color, 0.85, 0.12, 0.12, 1);
  expect_colour_near(e.lines[2].color, 0.13, 0.35, 0.85, 1);
  expect_series(out[1], "muscle/fibres", "S01/m2",
                {{"fibre_0_length", 0.1f},
                 {"fibre_0_strain", 0},
                 {"fibre_1_length", 0.15f},
                 {"fibre_1_strain", 0.15f / 0.1f - 1},
                 {"fibre_2_length", 0.05f},
                 {"fibre_2_strain", 0.05f / 0.1f - 1}});
}

TEST(recorder_scene, FibresPastThePointsAreLeftOut) {
  SceneBuilder scene;
  w::FibreSet f;
  f.muscle = "m2";
  f.header = frame_header();
  f.fibre_count = 1000;  // claims more fibres than its points hold
  f.segment_count = 1;
  f.points = {0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4};  // two whole fibres and half of one
  const auto out = add(scene, "msk::FibreSet", f);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(entity_of(out[0]).lines.size(), 2u);
}

TEST(recorder_scene, MarkersAreOneBallPerValidMarker) {
  SceneBuilder scene = with_model();
  w::MarkerFrame m;
  m.subject = "S01";
  m.header = frame_header();
  m.positions = {0.1f, 0.2f, 0.3f, 9, 9, 9, 0.4f, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f};
  m.valid = {true, false, true, true};
  const auto out = add(scene, "msk::MarkerFrame", m);
  ASSERT_EQ(out.size(), 2u);
  const auto e = entity_of(out[0]);
  EXPECT_EQ(e.id, "markers");
  expect_frame_metadata(e);
  ASSERT_EQ(e.spheres.size(), 3u);
  const std::vector<fx::Vector3> at = {{0.1f, 0.2f, 0.3f}, {0.4f, 0.5f, 0.6f}, {0.7f, 0.8f, 0.9f}};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(e.spheres[i].pose.position, at[i]) << "ball " << i;
    EXPECT_EQ(e.spheres[i].pose.orientation, (fx::Quaternion{0, 0, 0, 1}));
    EXPECT_DOUBLE_EQ(e.spheres[i].size.x, 0.014);
  }
  expect_series(out[1], "motion/markers", "S01", {{"markers_valid", 3}});
}

TEST(recorder_scene, RegionPosesAreTransformsFromTheWorldWithQuaternionReordered) {
  SceneBuilder scene = with_model();
  w::RegionPoses p;
  p.subject = "S01";
  p.header = frame_header();
  w::RegionPose pelvis;
  pelvis.region = "pelvis";
  pelvis.transform.q = {0.1, 0.2, 0.3, 0.4};  // w x y z
  pelvis.transform.t = {1.0, 2.0, 3.0};
  w::RegionPose femur;
  femur.region = "femur_r";
  femur.transform.q = {0.5, -0.5, 0.25, -0.25};
  femur.transform.t = {-0.1, 0.0, 0.9};
  p.poses = {pelvis, femur};
  const auto out = add(scene, "msk::RegionPoses", p);
  ASSERT_EQ(out.size(), 2u);
  ASSERT_EQ(out[0].channel, kTransformsChannel);
  EXPECT_EQ(out[0].key, "world");
  const auto t = msk::cdr::decode<fx::FrameTransforms>(out[0].cdr);
  ASSERT_EQ(t.transforms.size(), 2u);
  EXPECT_EQ(t.transforms[0].parent_frame_id, "world");
  EXPECT_EQ(t.transforms[0].child_frame_id, "pelvis");
  EXPECT_EQ(t.transforms[0].timestamp, time_of(kSourceNs));
  EXPECT_EQ(t.transforms[0].translation, (fx::Vector3{1.0, 2.0, 3.0}));
  EXPECT_EQ(t.transforms[0].rotation, (fx::Quaternion{.x = 0.2, .y = 0.3, .z = 0.4, .w = 0.1}));
  EXPECT_EQ(t.transforms[1].parent_frame_id, "world");
  EXPECT_EQ(t.transforms[1].child_frame_id, "femur_r");
  EXPECT_EQ(t.transforms[1].translation, (fx::Vector3{-0.1, 0.0, 0.9}));
  EXPECT_EQ(t.transforms[1].rotation, (fx::Quaternion{.x = -0.5, .y = 0.25, .z = -0.25, .w = 0.5}));
  expect_series(out[1], "motion/regions", "S01", {});
}

TEST(recorder_scene, LinesOfActionAreOneLineEach) {
  SceneBuilder scene = with_model();
  w::LineOfActionPaths p;
  p.subject = "S01";
  p.muscle = "m2";
  p.header = frame_header();
  w::WrappedLine a;
  a.name = "m2_anterior";
  a.points = {{0, 0, 0}, {0.1, 0.2, 0.3}, {0.2, 0.4, 0.5}};
  a.length = 0.55;
  w::WrappedLine b;
  b.name = "m2_posterior";
  b.points = {{1, 1, 1}, {1.5, 1, 1}};
  b.length = 0.5;
  b.wrapped = true;
  b.moment_arm_coordinates = {"hip_flexion_r", "hip_rotation_r"};
  b.moment_arms = {0.021, -0.004};
  p.lines = {a, b};
  const auto out = add(scene, "msk::LineOfActionPaths", p);
  ASSERT_EQ(out.size(), 2u);
  const auto e = entity_of(out[0]);
  EXPECT_EQ(e.id, "lines/m2");
  expect_frame_metadata(e);
  ASSERT_EQ(e.lines.size(), 2u);
  EXPECT_EQ(e.lines[0].type, fx::LineType::LINE_LIST);
  EXPECT_EQ(e.lines[0].indices, (std::vector<uint32_t>{0, 1, 1, 2}));
  EXPECT_EQ(e.lines[0].points, (std::vector<fx::Point3>{{0, 0, 0}, {0.1, 0.2, 0.3}, {0.2, 0.4, 0.5}}));
  EXPECT_EQ(e.lines[1].indices, (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(e.lines[1].points, (std::vector<fx::Point3>{{1, 1, 1}, {1.5, 1, 1}}));
  expect_series(out[1], "muscle/lines", "S01/m2",
                {{"m2_anterior_length", 0.55},
                 {"m2_posterior_length", 0.5},
                 {"m2_posterior_moment_arm_hip_flexion_r", 0.021},
                 {"m2_posterior_moment_arm_hip_rotation_r", -0.004}});
}

TEST(recorder_scene, JointValuesAreNamedByTheJointsCoordinates) {
  SceneBuilder scene = with_model();
  w::JointDefinition hip;
  hip.subject = "S01";
  hip.name = "hip_r";
  hip.coordinates = {"hip_flexion_r", "hip_adduction_r"};
  EXPECT_TRUE(add(scene, "msk::JointDefinition", hip, kModelNs).empty());
  w::JointCentres j;
  j.subject = "S01";
  j.header = frame_header();
  j.joints.push_back({.joint = "hip_r", .coordinates = {0.3, -0.1}});
  j.joints.push_back({.joint = "knee_r", .coordinates = {1.2}});  // not defined: numbered
  const auto out = add(scene, "msk::JointCentres", j);
  ASSERT_EQ(out.size(), 1u);
  expect_series(out[0], "motion/joints", "S01", {{"hip_flexion_r", 0.3}, {"hip_adduction_r", -0.1}, {"knee_r_0", 1.2}});
}

// Solved by whole-model inverse kinematics, the frame names every coordinate itself (the
// pelvis's translations too) and carries the marker errors: those are plotted instead.
TEST(recorder_scene, InverseKinematicsFramesPlotEveryCoordinateAndTheMarkerErrors) {
  SceneBuilder scene = with_model();
  w::JointCentres j;
  j.subject = "S01";
  j.header = frame_header();
  j.joints.push_back({.joint = "hip_r", .coordinates = {0.3, -0.1}});
  j.coordinate_names = {"pelvis_tilt", "pelvis_ty", "hip_flexion_r"};
  j.coordinate_values = {0.05, 1.01, 0.3};
  j.marker_errors = {
      .markers_used = 39, .total_squared_error = 0.018, .rms = 0.0215, .max = 0.078, .max_marker = "R.Acromium"};
  const auto out = add(scene, "msk::JointCentres", j);
  ASSERT_EQ(out.size(), 1u);
  expect_series(out[0], "motion/joints", "S01",
                {{"pelvis_tilt", 0.05},
                 {"pelvis_ty", 1.01},
                 {"hip_flexion_r", 0.3},
                 {"marker_error_total_squared", 0.018},
                 {"marker_error_rms", 0.0215},
                 {"marker_error_max", 0.078}});
}

TEST(recorder_scene, LatencyOfAStampFarFromTheReceiveTimeKeepsItsSign) {
  // The stamp comes off the wire: receive - stamp need not fit an int64.
  SceneBuilder scene;
  w::MarkerFrame m;
  m.header = frame_header();
  for (const int64_t stamp : {std::numeric_limits<int64_t>::min(), std::numeric_limits<int64_t>::max()}) {
    m.header.source_stamp_ns = stamp;
    const auto out = add(scene, "msk::MarkerFrame", m);
    ASSERT_EQ(out.size(), 2u);
    const double expected = (static_cast<double>(kReceiveNs) - static_cast<double>(stamp)) / 1e6;
    EXPECT_DOUBLE_EQ(series_of(out[1]).latency_ms, expected) << "stamp " << stamp;
  }
}

TEST(recorder_scene, TypesThatShowNothingGiveNothing) {
  SceneBuilder scene = with_model();
  const std::vector<std::byte> not_cdr(3, std::byte{0xEE});
  EXPECT_TRUE(scene.add("msk::ServiceStatus", not_cdr, kReceiveNs).empty());
  EXPECT_TRUE(scene.add("foxglove::SceneUpdate", not_cdr, kReceiveNs).empty());
}

TEST(recorder_scene, BytesThatAreNotTheTypeThrowCdrError) {
  SceneBuilder scene = with_model();
  // A string length far past the end, an XCDR2 header, three bytes.
  const std::vector<std::vector<std::byte>> garbage = {
      {std::byte{0}, std::byte{1}, std::byte{0}, std::byte{0}, std::byte{0xFF}, std::byte{0xFF}, std::byte{0xFF},
       std::byte{0x7F}},
      {std::byte{0}, std::byte{7}, std::byte{0}, std::byte{0}, std::byte{1}, std::byte{0}, std::byte{0}, std::byte{0},
       std::byte{0}},
      {std::byte{0}, std::byte{1}, std::byte{0}}};
  for (const char* type : {"msk::ModelInfo", "msk::MuscleDefinition", "msk::JointDefinition", "msk::MarkerSet",
                           "msk::MeshPart", "msk::RegionPoses", "msk::MarkerFrame", "msk::JointCentres",
                           "msk::LineOfActionPaths", "msk::DeformedMesh", "msk::FibreSet"})
    for (size_t g = 0; g < garbage.size(); ++g)
      EXPECT_THROW((void)scene.add(type, garbage[g], kReceiveNs), CdrError) << type << ", garbage " << g;
  // The model it had is still there.
  EXPECT_EQ(add(scene, "msk::DeformedMesh", m2_deformed()).size(), 2u);
}

TEST(recorder_scene, BagWriterCountsSamplesWithoutASceneAndStillRecordsThem) {
  msk::test_data::TempDir dir("msk-recorder-scene-");
  const auto path = dir / "scene.mcap";
  std::vector<std::byte> bad(16, std::byte{0xFF});
  bad[0] = bad[2] = bad[3] = std::byte{0};
  bad[1] = std::byte{1};  // plain CDR, then a string 4 GiB long
  {
    msk::recorder::BagWriter bag({.path = path, .foxglove_scene = true});
    const uint32_t meshes = bag.add_stream(recorder_test::stream("model/meshes", "msk::MeshPart", 1));
    const uint32_t markers = bag.add_stream(recorder_test::stream("motion/markers", "msk::MarkerFrame", 2));
    bag.write({.stream = meshes,
               .receive_ns = kModelNs,
               .source_ns = kModelNs,
               .sequence = 1,
               .cdr = msk::cdr::encode(hip_bone())});
    EXPECT_EQ(bag.scene_messages(), 1u);
    bag.write({.stream = meshes, .receive_ns = kModelNs + 1, .source_ns = kModelNs, .sequence = 2, .cdr = bad});
    EXPECT_EQ(bag.scene_failures(), 1u);
    EXPECT_NE(bag.first_scene_error().find("'model/meshes'"), std::string::npos) << bag.first_scene_error();
    EXPECT_NE(bag.first_scene_error().find("at byte"), std::string::npos) << bag.first_scene_error();
    bag.write({.stream = markers, .receive_ns = kReceiveNs, .source_ns = kSourceNs, .sequence = 1, .cdr = bad});
    EXPECT_EQ(bag.scene_failures(), 2u);
    EXPECT_NE(bag.first_scene_error().find("'model/meshes'"), std::string::npos) << "the first error stays";
    EXPECT_EQ(bag.messages(), 3u) << "samples without a scene are recorded all the same";
    EXPECT_EQ(bag.scene_messages(), 1u);
    bag.close();
  }
  // Read back as a recording: the scene channels are streams like any other.
  const auto back = recorder_test::read_all({path});
  const auto count = [&](const std::string& topic, const std::vector<std::byte>* data) {
    return std::count_if(back.begin(), back.end(), [&](const recorder_test::ReadSample& r) {
      return r.topic == topic && (!data || r.cdr == *data);
    });
  };
  EXPECT_EQ(back.size(), 4u);
  EXPECT_EQ(count("model/meshes", &bad), 1);
  EXPECT_EQ(count("motion/markers", &bad), 1);
  EXPECT_EQ(count("foxglove/scene", nullptr), 1);
}

}  // namespace
