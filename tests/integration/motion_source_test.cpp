// The motion source in-process, across vendors: the source (on the writer-side participant)
// streams the phantom's walk, a TRC trial and a .mot sweep through the phantom model; readers
// on the reader-side participant check the marker set (transient-local: a late joiner gets it
// once), frame count and order, gaps (invalid, never NaN), loops and frame ranges, and that
// the .mot markers are the landmarks moved by the hip joint. The pure parts (schedule,
// pacing, frame building) are tested without the bus.
#include <harness/bus_fixture.hpp>

#include <fusion/source/coordinate_markers.hpp>
#include <fusion/source/frames.hpp>
#include <fusion/source/inputs.hpp>
#include <fusion/source/motion_source.hpp>
#include <fusion/source/schedule.hpp>

#include <bus/reader.hpp>
#include <io/mot.hpp>
#include <model/kinematics.hpp>
#include <model/phantom.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace msk::testing;
using namespace msk;
namespace src = msk::fusion::source;

using MotionSourceOnBus = BusPairTest;

constexpr double kFloatTol = 1e-6;  // m: positions go as float

std::filesystem::path data_root() {
  if (const char* d = std::getenv("MSK_DATA_ROOT")) return d;
  return std::filesystem::path(__FILE__).parent_path() / "../../../shared/data";
}

std::filesystem::path walk_trc() { return data_root() / "gait2392-subject01/subject01_walk1.trc"; }

// Keep-all reader so the test never drops what the source delivered.
bus::QosSettings keep_all_stream() {
  auto q = bus::qos_for(bus::QosProfile::stream);
  q.history_depth = 0;
  return q;
}

// Takes frames until `n` arrived or the wait passes; then, once every reader acknowledged
// every frame the source wrote, whatever else it sent (extras the test must see) is here too.
std::vector<wire::MarkerFrame> collect(bus::Reader<wire::MarkerFrame>& reader, size_t n, src::MotionSource& source) {
  std::vector<wire::MarkerFrame> got;
  auto drain = [&] {
    while (auto r = reader.try_take()) got.push_back(std::move(r->data));
  };
  wait_until(
      [&] {
        drain();
        return got.size() >= n;
      },
      kWait);
  EXPECT_TRUE(source.wait_for_acknowledgments(kWait)) << "the reader never acknowledged the frames";
  drain();
  return got;
}

src::LoadedInput phantom_walk(int frames, int gap_every) {
  return src::load_input({.phantom = true, .gap_every = gap_every, .phantom_frames = frames});
}

// The frame matches row `row` of `trial`: gaps invalid at 0, valid markers at the trial's
// position (float), never a NaN.
void expect_frame_is_row(const wire::MarkerFrame& f, const io::MarkerTrial& trial, int64_t row) {
  const auto markers = static_cast<size_t>(trial.marker_count());
  ASSERT_EQ(f.positions.size(), 3 * markers);
  ASSERT_EQ(f.valid.size(), markers);
  for (size_t m = 0; m < markers; ++m) {
    for (size_t k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(f.positions[3 * m + k])) << "frame " << row;
    if (!trial.is_valid(row, static_cast<Eigen::Index>(m))) {
      EXPECT_FALSE(f.valid[m]) << "row " << row << " marker " << m;
      for (size_t k = 0; k < 3; ++k) EXPECT_EQ(f.positions[3 * m + k], 0.0f);
    } else {
      EXPECT_TRUE(f.valid[m]) << "row " << row << " marker " << m;
      const Eigen::Vector3d p = trial.position(row, static_cast<Eigen::Index>(m));
      for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(f.positions[3 * m + k], p[k], kFloatTol) << "row " << row;
    }
  }
}

// --- Pure logic -------------------------------------------------------------------------

TEST(FrameSchedule, RangeIsInclusiveStartExclusiveEnd) {
  src::FrameSchedule s(100, {.start_frame = 10, .end_frame = 13});
  EXPECT_EQ(s.total(), 3u);
  std::vector<int64_t> rows;
  while (auto f = s.next()) {
    EXPECT_EQ(f->frame_index, static_cast<uint64_t>(f->row));
    rows.push_back(f->row);
  }
  EXPECT_EQ(rows, (std::vector<int64_t>{10, 11, 12}));
  EXPECT_FALSE(s.next().has_value());
}

TEST(FrameSchedule, LoopKeepsTheFrameIndexIncreasing) {
  src::FrameSchedule s(100, {.start_frame = 5, .end_frame = 8, .loop = true, .max_frames = 7});
  EXPECT_EQ(s.total(), 7u);
  std::vector<int64_t> rows;
  std::vector<uint64_t> index, loops;
  while (auto f = s.next()) {
    rows.push_back(f->row);
    index.push_back(f->frame_index);
    loops.push_back(f->loop);
  }
  EXPECT_EQ(rows, (std::vector<int64_t>{5, 6, 7, 5, 6, 7, 5}));
  EXPECT_EQ(index, (std::vector<uint64_t>{5, 6, 7, 8, 9, 10, 11}));
  EXPECT_EQ(loops, (std::vector<uint64_t>{0, 0, 0, 1, 1, 1, 2}));
}

TEST(FrameSchedule, LimitAndEndlessLoop) {
  src::FrameSchedule limited(10, {.max_frames = 4});
  int n = 0;
  while (limited.next()) ++n;
  EXPECT_EQ(n, 4);
  src::FrameSchedule endless(2, {.loop = true});
  EXPECT_FALSE(endless.total().has_value());
  for (int i = 0; i < 1000; ++i) ASSERT_TRUE(endless.next().has_value());
}

TEST(FrameSchedule, RejectsBadRanges) {
  EXPECT_THROW(src::FrameSchedule(0, {}), std::invalid_argument);
  EXPECT_THROW(src::FrameSchedule(10, {.start_frame = -1}), std::invalid_argument);
  EXPECT_THROW(src::FrameSchedule(10, {.end_frame = 11}), std::invalid_argument);
  EXPECT_THROW(src::FrameSchedule(10, {.start_frame = 5, .end_frame = 5}), std::invalid_argument);
  EXPECT_THROW(src::FrameSchedule(10, {.start_frame = 10}), std::invalid_argument);
  EXPECT_THROW(src::FrameSchedule(10, {.max_frames = -2}), std::invalid_argument);
}

TEST(FramePacing, DeadlinesAreAbsolute) {
  using std::chrono::nanoseconds;
  EXPECT_EQ(src::frame_offset(0, 100, 1), nanoseconds(0));
  EXPECT_EQ(src::frame_offset(1, 100, 1), nanoseconds(10'000'000));
  EXPECT_EQ(src::frame_offset(3, 60, 1), nanoseconds(50'000'000));
  EXPECT_EQ(src::frame_offset(3, 60, 2), nanoseconds(25'000'000));
  // 60 Hz: a period is not a whole number of ns, yet frame 6'000'000 is due at exactly 100000 s.
  EXPECT_EQ(src::frame_offset(6'000'000, 60, 1), nanoseconds(100'000'000'000'000));
  EXPECT_THROW(src::frame_offset(1, 0, 1), std::invalid_argument);
  EXPECT_THROW(src::frame_offset(1, 100, -1), std::invalid_argument);
  EXPECT_THROW(src::frame_offset(1, std::numeric_limits<double>::quiet_NaN(), 1), std::invalid_argument);
}

io::MarkerTrial hostile_trial() {
  io::MarkerTrial t;
  t.resize(3, 3);
  t.marker_names = {"A", "B", "C"};
  t.frame_rate_hz = 50;
  t.source = "hostile";
  for (Eigen::Index f = 0; f < 3; ++f)
    for (Eigen::Index m = 0; m < 3; ++m)
      t.set_position(f, m, Eigen::Vector3d(0.1 * static_cast<double>(f), 0.2 * static_cast<double>(m), 1.0));
  t.set_gap(0, 1);
  // Flagged valid but not a measurement: NaN, infinite, too large for a float.
  t.positions_m(1, 0) = std::numeric_limits<double>::quiet_NaN();
  t.positions_m(1, 5) = std::numeric_limits<double>::infinity();
  t.positions_m(2, 7) = 1e39;
  return t;
}

TEST(MarkerFrames, GapsAndNonFiniteValidMarkersGoInvalidAtZero) {
  const io::MarkerTrial t = hostile_trial();
  wire::MarkerFrame f;
  auto c = src::fill_marker_frame(t, 0, "s", 7, 123, f);
  EXPECT_EQ(f.subject, "s");
  EXPECT_EQ(f.header.frame_index, 7u);
  EXPECT_EQ(f.header.source_stamp_ns, 123);
  EXPECT_EQ(f.header.model_revision, 0u);
  EXPECT_EQ(c.gaps, 1u);
  EXPECT_EQ(c.sanitised, 0u);
  EXPECT_EQ(f.valid, (std::vector<bool>{true, false, true}));
  EXPECT_EQ(f.positions[3], 0.0f);
  c = src::fill_marker_frame(t, 1, "s", 8, 0, f);
  EXPECT_EQ(c.gaps, 2u);
  EXPECT_EQ(c.sanitised, 2u);
  EXPECT_EQ(f.valid, (std::vector<bool>{false, false, true}));
  c = src::fill_marker_frame(t, 2, "s", 9, 0, f);
  EXPECT_EQ(c.sanitised, 1u);
  EXPECT_EQ(f.valid, (std::vector<bool>{true, true, false}));
  for (float v : f.positions) EXPECT_TRUE(std::isfinite(v));
  EXPECT_THROW(src::fill_marker_frame(t, 3, "s", 0, 0, f), std::out_of_range);
  EXPECT_THROW(src::fill_marker_frame(t, -1, "s", 0, 0, f), std::out_of_range);
}

TEST(MarkerFrames, ShapeChecks) {
  io::MarkerTrial t = hostile_trial();
  EXPECT_NO_THROW(src::check_shape(t));
  t.frame_rate_hz = 0;
  EXPECT_THROW(src::check_shape(t), std::invalid_argument);
  t = hostile_trial();
  t.valid.pop_back();
  EXPECT_THROW(src::check_shape(t), std::invalid_argument);
  EXPECT_THROW(src::check_shape(io::MarkerTrial{}), std::invalid_argument);
}

TEST(Inputs, ExactlyOneInput) {
  EXPECT_THROW(src::load_input({}), std::invalid_argument);
  EXPECT_THROW(src::load_input({.trc = "a.trc", .phantom = true}), std::invalid_argument);
  EXPECT_THROW(src::load_input({.mot = "a.mot"}), std::invalid_argument);  // no model
  EXPECT_THROW(src::load_input({.phantom = true, .manifest = "m.textproto"}), std::invalid_argument);
  const auto in = phantom_walk(10, 0);
  EXPECT_EQ(in.subject, "phantom");
  EXPECT_EQ(in.trial.frame_count(), 10);
  EXPECT_EQ(in.trial.marker_count(), 8);
}

// --- .mot through the phantom model -----------------------------------------------------

const model::PatientModel& phantom_model() {
  static const model::PatientModel m = model::make_phantom_model();
  return m;
}

// A hip flexion sweep with some adduction, in degrees; pelvis_tx is not a model coordinate.
io::CoordinateTrial sweep() {
  std::string text =
      "sweep\nversion=1\nnRows=21\nnColumns=4\ninDegrees=yes\nendheader\n"
      "time\tpelvis_tx\thip_flexion_r\thip_adduction_r\n";
  for (int i = 0; i <= 20; ++i)
    text += std::to_string(i * 0.01) + "\t0.5\t" + std::to_string(-10 + 3 * i) + "\t" + std::to_string(0.5 * i) + "\n";
  return io::parse_mot(text, "sweep.mot");
}

// Every landmark of the phantom's sweep trial where the hip joint puts it.
void expect_markers_follow_the_hip(const wire::MarkerFrame& f, const io::CoordinateTrial& c, int64_t row,
                                   const std::vector<src::VirtualMarker>& markers) {
  const model::PatientModel& m = phantom_model();
  const auto& hip = *m.find_joint("hip_r");
  const std::vector<double> q{c.values(row, 1), c.values(row, 2), 0.0};
  const model::Pose femur = model::joint_motion(hip, q);
  ASSERT_EQ(f.positions.size(), 3 * markers.size());
  for (size_t i = 0; i < markers.size(); ++i) {
    const bool on_femur = m.regions[markers[i].region].name == "femur_r";
    const Eigen::Vector3d expected = on_femur ? femur * markers[i].rest_position : markers[i].rest_position;
    EXPECT_TRUE(f.valid[i]);
    for (size_t k = 0; k < 3; ++k)
      EXPECT_NEAR(f.positions[3 * i + k], expected[k], kFloatTol) << markers[i].name << " row " << row;
  }
}

TEST(CoordinateMarkers, MotionLandmarksAndColumnMapping) {
  const auto cm = src::markers_from_coordinates(phantom_model(), sweep());
  std::vector<std::string> names;
  for (const auto& v : cm.markers) names.push_back(v.name);
  EXPECT_EQ(names, (std::vector<std::string>{"RASI", "LASI", "RPSI", "LPSI", "RTHU", "RTHD", "RFCL", "RFCM"}));
  EXPECT_EQ(cm.trial.marker_names, names);
  EXPECT_NEAR(cm.trial.frame_rate_hz, 100.0, 1e-9);
  EXPECT_EQ(cm.trial.frame_count(), 21);
  EXPECT_EQ(cm.mapping.used, (std::vector<std::string>{"hip_flexion_r", "hip_adduction_r"}));
  EXPECT_EQ(cm.mapping.ignored, (std::vector<std::string>{"pelvis_tx"}));
  EXPECT_EQ(cm.mapping.at_rest, (std::vector<std::string>{"hip_rotation_r"}));
  EXPECT_NO_THROW(cm.trial.check());
}

TEST(CoordinateMarkers, ARegionWithFewMotionLandmarksGivesAllItsLandmarks) {
  model::PatientModel m = phantom_model();
  for (auto& l : m.regions[1].landmarks) l.motion_landmark = l.name == "RTHU" || l.name == "RFCL";
  std::vector<std::string> femur;
  for (const auto& v : src::virtual_markers(m))
    if (v.region == 1) femur.push_back(v.name);
  // All seven femur landmarks, HJC included (the pelvis's HJC is not a marker: the pelvis has 4).
  EXPECT_EQ(femur, (std::vector<std::string>{"RTHU", "RTHD", "RFCL", "RFCM", "R_Lat_Epi", "R_Med_Epi", "HJC"}));
}

TEST(CoordinateMarkers, RejectsUselessInput) {
  io::CoordinateTrial c = sweep();
  c.names = {"a", "b", "c"};
  EXPECT_THROW(src::markers_from_coordinates(phantom_model(), c), std::invalid_argument);  // no model coordinate
  c = sweep();
  c.times_s[3] = c.times_s[2];
  EXPECT_THROW(src::markers_from_coordinates(phantom_model(), c), std::invalid_argument);
  c = sweep();
  c.values(4, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(src::markers_from_coordinates(phantom_model(), c), std::invalid_argument);
}

TEST(CoordinateMarkers, LhdlFlexionSweepOnThePhantom) {
  const auto path = data_root() / "lhdl-hip/kinematics/hip_flexion.mot";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not present";
  const io::CoordinateTrial c = io::read_mot(path);
  const auto cm = src::markers_from_coordinates(phantom_model(), c);
  EXPECT_EQ(cm.trial.frame_count(), c.row_count());
  EXPECT_EQ(cm.mapping.used, (std::vector<std::string>{"hip_flexion_r", "hip_adduction_r", "hip_rotation_r"}));
  const auto& hip = *phantom_model().find_joint("hip_r");
  const auto col = *c.column_index("hip_flexion_r");
  for (Eigen::Index row = 0; row < c.row_count(); row += 10) {
    const model::Pose femur = model::joint_motion(hip, std::vector<double>{c.values(row, col), 0.0, 0.0});
    const auto m = *cm.trial.marker_index("RFCL");
    EXPECT_NEAR((cm.trial.position(row, m) - femur * cm.markers[m].rest_position).norm(), 0.0, 1e-12);
  }
}

// --- On the bus -------------------------------------------------------------------------

TEST_P(MotionSourceOnBus, PhantomFastStreamsEveryFrameInOrderWithGaps) {
  src::LoadedInput in = phantom_walk(120, 5);
  const io::MarkerTrial trial = in.trial;
  bus::Reader<wire::MarkerSet> early_set(reader_side(), src::topics::marker_set, bus::QosProfile::model);
  bus::Reader<wire::MarkerFrame> frames(reader_side(), src::topics::markers, keep_all_stream());
  src::MotionSource source(writer_side(), std::move(in.trial),
                           {.subject = "phantom", .source = in.source, .fast = true});
  ASSERT_TRUE(source.wait_for_subscribers(1, kWait));
  // Both sides: a volatile Cyclone reader drops a Fast DDS writer's frames sent before it matched.
  ASSERT_TRUE(frames.wait_for_matched(1, kWait));
  const auto before = std::chrono::system_clock::now();
  const src::StreamReport r = source.stream({});
  EXPECT_EQ(r.frames_sent, 120u);
  EXPECT_EQ(r.first_frame_index, 0u);
  EXPECT_EQ(r.last_frame_index, 119u);
  EXPECT_EQ(r.sanitised, 0u);
  EXPECT_EQ(r.gaps, 120u / 5);  // frame 0, 5, 10, ...: one marker each

  const auto got = collect(frames, 120, source);
  ASSERT_EQ(got.size(), 120u);
  uint64_t gaps = 0;
  const int64_t before_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(before.time_since_epoch()).count();
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].subject, "phantom");
    EXPECT_EQ(got[i].header.frame_index, i);
    EXPECT_EQ(got[i].header.model_revision, 0u);
    EXPECT_GE(got[i].header.source_stamp_ns, before_ns);
    if (i > 0) {
      EXPECT_GE(got[i].header.source_stamp_ns, got[i - 1].header.source_stamp_ns);
    }
    expect_frame_is_row(got[i], trial, static_cast<int64_t>(i));
    for (bool v : got[i].valid) gaps += v ? 0 : 1;
  }
  EXPECT_EQ(gaps, 24u);

  // The marker set arrived once to the reader that was there, and reaches a late joiner.
  auto set = early_set.take(kWait);
  ASSERT_TRUE(set.has_value());
  EXPECT_EQ(set->data, source.marker_set());
  EXPECT_EQ(set->data.subject, "phantom");
  EXPECT_EQ(set->data.names, trial.marker_names);
  EXPECT_DOUBLE_EQ(set->data.frame_rate_hz, 100.0);
  EXPECT_EQ(set->data.source, "phantom walk");
  bus::Reader<wire::MarkerSet> late_set(reader_side(), src::topics::marker_set, bus::QosProfile::model);
  auto late = late_set.take(kWait);
  ASSERT_TRUE(late.has_value()) << "a late joiner did not get the marker set";
  EXPECT_EQ(late->data, source.marker_set());
  // Once both readers acknowledged all the source wrote, a second marker set would be here.
  ASSERT_TRUE(source.wait_for_acknowledgments(kWait));
  EXPECT_FALSE(early_set.try_take().has_value()) << "marker set sent more than once";
  EXPECT_FALSE(late_set.try_take().has_value()) << "marker set sent more than once";
}

TEST_P(MotionSourceOnBus, TrcRangeLoopAndLimit) {
  if (!std::filesystem::exists(walk_trc())) GTEST_SKIP() << walk_trc() << " not present";
  src::LoadedInput in = src::load_input({.trc = walk_trc().string()});
  EXPECT_EQ(in.subject, "subject01_walk1");
  const io::MarkerTrial trial = in.trial;
  ASSERT_EQ(trial.frame_count(), 151);
  bus::Reader<wire::MarkerFrame> frames(reader_side(), src::topics::markers, keep_all_stream());
  src::MotionSource source(writer_side(), std::move(in.trial), {.subject = in.subject, .fast = true});
  ASSERT_TRUE(source.wait_for_subscribers(1, kWait));
  // Both sides: a volatile Cyclone reader drops a Fast DDS writer's frames sent before it matched.
  ASSERT_TRUE(frames.wait_for_matched(1, kWait));
  // Rows 140..150 (end exclusive 151 = the trial's end) twice and 3 more: 25 frames.
  const auto r = source.stream({.schedule = {.start_frame = 140, .end_frame = 151, .loop = true, .max_frames = 25}});
  EXPECT_EQ(r.frames_sent, 25u);
  EXPECT_EQ(r.loops, 2u);
  const auto got = collect(frames, 25, source);
  ASSERT_EQ(got.size(), 25u);
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].subject, "subject01_walk1");
    EXPECT_EQ(got[i].header.frame_index, 140 + i) << "frame_index keeps increasing across loops";
    expect_frame_is_row(got[i], trial, 140 + static_cast<int64_t>(i % 11));
  }

  // An end frame before the trial's end is respected (exclusive).
  const auto r2 = source.stream({.schedule = {.start_frame = 3, .end_frame = 9}});
  EXPECT_EQ(r2.frames_sent, 6u);
  const auto got2 = collect(frames, 6, source);
  ASSERT_EQ(got2.size(), 6u);
  for (size_t i = 0; i < got2.size(); ++i) {
    EXPECT_EQ(got2[i].header.frame_index, 3 + i);
    expect_frame_is_row(got2[i], trial, 3 + static_cast<int64_t>(i));
  }
}

TEST_P(MotionSourceOnBus, PacedStreamTakesTheTrialsTime) {
  src::LoadedInput in = phantom_walk(31, 0);
  bus::Reader<wire::MarkerFrame> frames(reader_side(), src::topics::markers, keep_all_stream());
  src::MotionSource source(writer_side(), std::move(in.trial), {.subject = "phantom", .stream_depth = 64});
  ASSERT_TRUE(source.wait_for_subscribers(1, kWait));
  // Both sides: a volatile Cyclone reader drops a Fast DDS writer's frames sent before it matched.
  ASSERT_TRUE(frames.wait_for_matched(1, kWait));
  // 31 frames at 100 Hz, twice as fast: the last is due 30 * 5 ms = 150 ms after the first.
  const auto r = source.stream({.speed = 2.0});
  EXPECT_EQ(r.frames_sent, 31u);
  EXPECT_GE(r.elapsed_s, 0.150);
  EXPECT_LT(r.elapsed_s, 1.0);
  const auto got = collect(frames, 31, source);
  ASSERT_EQ(got.size(), 31u);
  for (size_t i = 0; i < got.size(); ++i) EXPECT_EQ(got[i].header.frame_index, i);
  // Stamps follow the pacing: first to last about 150 ms.
  const double span_s =
      static_cast<double>(got.back().header.source_stamp_ns - got.front().header.source_stamp_ns) / 1e9;
  EXPECT_GE(span_s, 0.140);
  EXPECT_LT(span_s, 1.0);
}

TEST_P(MotionSourceOnBus, NonFiniteValidMarkersArriveAsGaps) {
  bus::Reader<wire::MarkerFrame> frames(reader_side(), src::topics::markers, keep_all_stream());
  src::MotionSource source(writer_side(), hostile_trial(), {.subject = "hostile", .fast = true});
  ASSERT_TRUE(source.wait_for_subscribers(1, kWait));
  // Both sides: a volatile Cyclone reader drops a Fast DDS writer's frames sent before it matched.
  ASSERT_TRUE(frames.wait_for_matched(1, kWait));
  const auto r = source.stream({});
  EXPECT_EQ(r.frames_sent, 3u);
  EXPECT_EQ(r.sanitised, 3u);
  EXPECT_EQ(r.gaps, 4u);
  const auto got = collect(frames, 3, source);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].valid, (std::vector<bool>{true, false, true}));
  EXPECT_EQ(got[1].valid, (std::vector<bool>{false, false, true}));
  EXPECT_EQ(got[2].valid, (std::vector<bool>{true, true, false}));
  for (const auto& f : got)
    for (size_t m = 0; m < 3; ++m) {
      for (size_t k = 0; k < 3; ++k) {
        EXPECT_TRUE(std::isfinite(f.positions[3 * m + k]));
        if (!f.valid[m]) {
          EXPECT_EQ(f.positions[3 * m + k], 0.0f);
        }
      }
    }
}

TEST_P(MotionSourceOnBus, MotSweepDrivesTheLandmarksThroughTheHip) {
  const io::CoordinateTrial c = sweep();
  auto cm = src::markers_from_coordinates(phantom_model(), c);
  const auto markers = cm.markers;
  bus::Reader<wire::MarkerFrame> frames(reader_side(), src::topics::markers, keep_all_stream());
  src::MotionSource source(writer_side(), std::move(cm.trial), {.subject = phantom_model().subject, .fast = true});
  ASSERT_TRUE(source.wait_for_subscribers(1, kWait));
  // Both sides: a volatile Cyclone reader drops a Fast DDS writer's frames sent before it matched.
  ASSERT_TRUE(frames.wait_for_matched(1, kWait));
  EXPECT_EQ(source.stream({}).frames_sent, 21u);
  const auto got = collect(frames, 21, source);
  ASSERT_EQ(got.size(), 21u);
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].header.frame_index, i);
    expect_markers_follow_the_hip(got[i], c, static_cast<int64_t>(i), markers);
  }
  // The femur really moved: RFCL at the end of the sweep (50 degrees of flexion) is anterior.
  EXPECT_GT(got.back().positions[size_t{3} * 6], got.front().positions[size_t{3} * 6] + 0.1);
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, MotionSourceOnBus, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
