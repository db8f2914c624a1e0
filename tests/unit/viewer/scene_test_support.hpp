#pragma once
// Helpers of the scene tests (scene_test.cpp, scene_input_test.cpp): a cursor's next message
// parsed, the items of a frame header, samples of the phantom, and the fixture with the
// phantom model set. In an unnamed namespace: each test file has its own copy.
#include <viewer/message.hpp>
#include <viewer/scene.hpp>

#include <model/phantom.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace {

using msk::viewer::ClientCursor;
using msk::viewer::InputError;
using msk::viewer::InputProblem;
using msk::viewer::Scene;
using nlohmann::json;
namespace wire = msk::wire;
namespace model = msk::model;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr float nanf = std::numeric_limits<float>::quiet_NaN();
constexpr float inff = std::numeric_limits<float>::infinity();

/// A message of the scene, parsed (its bytes kept alive with it).
struct Got {
  std::shared_ptr<const std::string> bytes;
  /// Mutable so that a test looking up a key the header lacks gets null, not undefined behaviour.
  mutable msk::viewer::ParsedMessage parsed;
  bool model = false;
  json& header() const { return parsed.header; }
};

inline std::optional<Got> next(const Scene& scene, ClientCursor& cursor) {
  auto out = scene.next_message(cursor);
  if (!out) return std::nullopt;
  EXPECT_TRUE(out->bytes);
  Got got{.bytes = out->bytes, .model = out->model};
  got.parsed = msk::viewer::parse_message(std::as_bytes(std::span(got.bytes->data(), got.bytes->size())));
  EXPECT_EQ(got.header()["type"], got.model ? "model" : "frame");
  return got;
}

/// The frame message's keys besides the ones every frame has.
inline std::set<std::string> items_of(const json& header) {
  std::set<std::string> out;
  for (const auto& [key, value] : header.items())
    if (key != "type" && key != "revision" && key != "frame" && key != "source_stamp_ms" && key != "sent_ms" &&
        key != "skipped")
      out.insert(key);
  return out;
}

/// The muscles listed in header[key] ("lines", "meshes", "fibres").
inline std::set<std::string> muscles_of(const json& header, const std::string& key) {
  std::set<std::string> out;
  if (header.contains(key))
    for (const auto& item : header[key]) out.insert(item["muscle"].get<std::string>());
  return out;
}

inline const json* find_muscle_item(const json& header, const std::string& key, const std::string& muscle) {
  if (!header.contains(key)) return nullptr;
  for (const auto& item : header[key])
    if (item["muscle"] == muscle) return &item;
  return nullptr;
}

/// Samples of the phantom (or a model made like it).
struct Samples {
  const model::PatientModel& m;

  static int64_t stamp_ns(uint64_t frame) {
    return 1'765'900'000'000'000'000 + static_cast<int64_t>(frame) * 10'000'000;
  }
  wire::FrameHeader header(uint64_t frame) const {
    return {.frame_index = frame, .source_stamp_ns = stamp_ns(frame), .model_revision = m.revision};
  }
  wire::RegionPoses poses(uint64_t frame) const {
    wire::RegionPoses out{.subject = m.subject, .header = header(frame)};
    for (const auto& r : m.regions)
      out.poses.push_back({.region = r.name,
                           .transform = {.q = {1, 0, 0, 0}, .t = {0.01 * double(frame), 0, 0.5}},
                           .residual_rms = 0.004,
                           .markers_used = 4,
                           .quality = wire::PoseQuality::POSE_DEGRADED});
    return out;
  }
  wire::JointCentres joints(uint64_t frame) const {
    return {.subject = m.subject,
            .header = header(frame),
            .joints = {{.joint = "hip_r", .centre = {0, 0, 1}, .coordinates = {0.31, -0.02, 0.05 * double(frame)}}}};
  }
  wire::MarkerFrame markers(uint64_t frame, size_t count = 2) const {
    wire::MarkerFrame out{.subject = m.subject, .header = header(frame)};
    for (size_t i = 0; i < count; ++i) {
      for (int k = 0; k < 3; ++k) out.positions.push_back(float(i) + 0.1f * float(k) + 0.001f * float(frame));
      out.valid.push_back(true);
    }
    return out;
  }
  wire::LineOfActionPaths lines(const std::string& muscle, uint64_t frame) const {
    return {.subject = m.subject,
            .muscle = muscle,
            .header = header(frame),
            .lines = {{.name = muscle + "_line",
                       .points = {{0, 0, 0}, {0.01, 0.02, 0.03 * double(frame)}, {0, 0, 0.1}},
                       .length = 0.1 + 0.001 * double(frame),
                       .wrapped = true}}};
  }
  wire::DeformedMesh mesh(const std::string& muscle, uint64_t frame) const {
    wire::DeformedMesh out{.subject = m.subject, .muscle = muscle, .header = header(frame)};
    const auto& v = m.find_mesh(m.find_muscle(muscle)->mesh_part)->mesh.vertices;
    for (Eigen::Index i = 0; i < v.rows(); ++i)
      for (int k = 0; k < 3; ++k) out.vertices.push_back(static_cast<float>(v(i, k) + 1e-4 * double(frame)));
    out.diagnostics.volume_error_percent = 0.125;
    out.diagnostics.penetrating_vertices = 3;
    return out;
  }
  wire::FibreSet fibres(const std::string& muscle, uint64_t frame) const {
    wire::FibreSet out{
        .subject = m.subject, .muscle = muscle, .header = header(frame), .fibre_count = 4, .segment_count = 3};
    for (int i = 0; i < 4 * 4 * 3; ++i) out.points.push_back(0.001f * float(i) + 0.0001f * float(frame));
    out.lengths = {0.1f, 0.11f, 0.12f, 0.13f + 0.001f * float(frame)};
    out.rest_lengths = {0.1f, 0.1f, 0.1f, 0.1f};
    return out;
  }
};

class viewer_scene : public ::testing::Test {
 protected:
  viewer_scene() : model_(model::make_phantom_model()), s{model_} {}
  /// Sets the model and takes its message on `cursor`.
  void start(ClientCursor& cursor) {
    scene.set_model(model_);
    const auto got = next(scene, cursor);
    ASSERT_TRUE(got);
    ASSERT_TRUE(got->model);
  }
  const std::string& muscle(size_t i) const { return model_.muscles.at(i).name; }

  model::PatientModel model_;
  Samples s;
  Scene scene;
};

}  // namespace
