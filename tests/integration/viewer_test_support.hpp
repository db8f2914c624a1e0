#pragma once
// The viewer bridge test's fixture: the bridge (scene, bus side spun on a thread of its own,
// server on a free loopback port) on the reader side's participant, and a publisher of the
// model and of per-frame samples on the writer side's.
#include <harness/bus_fixture.hpp>

#include <model_bus/model_bus.hpp>
#include <model/phantom.hpp>
#include <viewer_node/viewer_bridge.hpp>
#include <viewer_node/viewer_client.hpp>
#include <viewer_node/viewer_server.hpp>
#include <viewer/message.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <thread>

namespace msk::testing {

/// Publishes per-frame samples of a model the way the pipeline's services do.
struct FramePublisher {
  explicit FramePublisher(const bus::Participant& p)
      : regions(p, viewer::topics::regions, bus::QosProfile::stream, 64),
        joints(p, viewer::topics::joints, bus::QosProfile::stream, 64),
        markers(p, viewer::topics::markers, bus::QosProfile::stream, 64),
        lines(p, viewer::topics::lines, bus::QosProfile::stream, 64),
        meshes(p, viewer::topics::meshes, bus::QosProfile::stream, 256),
        fibres(p, viewer::topics::fibres, bus::QosProfile::stream, 64),
        parts(p, model::topics::meshes, bus::QosProfile::model),
        info(p, model::topics::info, bus::QosProfile::model) {}

  /// Waits until the bridge's readers have matched every per-frame writer.
  bool wait_for_bridge(std::chrono::milliseconds timeout) const {
    return wait_until(
        [&] {
          return regions.matched() && joints.matched() && markers.matched() && lines.matched() && meshes.matched() &&
                 fibres.matched();
        },
        timeout);
  }
  int64_t stamp_ns(uint64_t frame) const {
    return 1'700'000'000'000'000'000 + static_cast<int64_t>(frame) * 10'000'000;
  }
  wire::FrameHeader header(const model::PatientModel& m, uint64_t frame) const {
    return {.frame_index = frame, .source_stamp_ns = stamp_ns(frame), .model_revision = m.revision};
  }
  wire::DeformedMesh mesh_sample(const model::PatientModel& m, const model::Muscle& muscle, uint64_t frame) const {
    wire::DeformedMesh out{.subject = m.subject, .muscle = muscle.name, .header = header(m, frame)};
    const auto& v = m.find_mesh(muscle.mesh_part)->mesh.vertices;
    for (Eigen::Index i = 0; i < v.rows(); ++i)
      for (int k = 0; k < 3; ++k) out.vertices.push_back(static_cast<float>(v(i, k) + 1e-4 * double(frame)));
    out.diagnostics.volume_error_percent = 0.01 * double(frame);
    return out;
  }
  wire::FibreSet fibre_set(const model::PatientModel& m, const model::Muscle& muscle, uint64_t frame) const {
    wire::FibreSet out{
        .subject = m.subject, .muscle = muscle.name, .header = header(m, frame), .fibre_count = 4, .segment_count = 3};
    for (int i = 0; i < 4 * 4 * 3; ++i) out.points.push_back(0.001f * float(i) + 0.0001f * float(frame));
    out.lengths = {0.1f, 0.11f, 0.12f, 0.13f + 0.001f * float(frame)};
    out.rest_lengths = {0.1f, 0.1f, 0.1f, 0.1f};
    return out;
  }
  /// One sample of every per-frame topic for frame `frame`.
  void publish_all(const model::PatientModel& m, uint64_t frame) {
    wire::RegionPoses poses{.subject = m.subject, .header = header(m, frame)};
    for (const auto& r : m.regions)
      poses.poses.push_back({.region = r.name, .transform = {.q = {1, 0, 0, 0}, .t = {0, 0, 0.01}}});
    regions.write(poses);
    joints.write({.subject = m.subject,
                  .header = header(m, frame),
                  .joints = {{.joint = "hip_r", .coordinates = {0.1, 0.2, 0.3}}}});
    markers.write(
        {.subject = m.subject, .header = header(m, frame), .positions = {0, 0, 1, 0, 1, 0}, .valid = {true, false}});
    for (const auto& muscle : m.muscles) {
      lines.write({.subject = m.subject,
                   .muscle = muscle.name,
                   .header = header(m, frame),
                   .lines = {{.name = "l", .points = {{0, 0, 0}, {0, 0, 0.1}}, .length = 0.1}}});
      meshes.write(mesh_sample(m, muscle, frame));
      fibres.write(fibre_set(m, muscle, frame));
    }
  }
  /// Announces revision + 1 of `m` with its first mesh's arrays torn (4 vertex values).
  void publish_torn_revision(const model::PatientModel& m) {
    const auto& part = m.meshes.front();
    parts.write({.subject = m.subject,
                 .part = part.name,
                 .revision = m.revision + 1,
                 .region = part.region,
                 .vertices = {0, 0, 0, 1},
                 .triangles = {0, 1, 2}});
    wire::ModelInfo i{.subject = m.subject, .revision = m.revision + 1, .source = m.source};
    for (const auto& mesh : m.meshes) i.meshes.push_back(mesh.name);
    info.write(i);
  }

  bus::Writer<wire::RegionPoses> regions;
  bus::Writer<wire::JointCentres> joints;
  bus::Writer<wire::MarkerFrame> markers;
  bus::Writer<wire::LineOfActionPaths> lines;
  bus::Writer<wire::DeformedMesh> meshes;
  bus::Writer<wire::FibreSet> fibres;
  bus::Writer<wire::MeshPart> parts;
  bus::Writer<wire::ModelInfo> info;
};

/// The phantom with its first muscle's surface replaced by one of `vertices` vertices.
inline model::PatientModel big_muscle_model(int vertices) {
  auto m = model::make_phantom_model();
  auto* part = const_cast<model::MeshPart*>(m.find_mesh(m.muscles.front().mesh_part));
  part->mesh.vertices.resize(vertices, 3);
  for (int i = 0; i < vertices; ++i)
    part->mesh.vertices.row(i) << 0.001 * (i % 100), 0.001 * (i / 100 % 100), 0.001 * (i / 10000);
  part->mesh.triangles.resize(vertices / 3, 3);
  for (int t = 0; t < vertices / 3; ++t) part->mesh.triangles.row(t) << 3 * t, 3 * t + 1, 3 * t + 2;
  return m;
}

class ViewerOnBus : public BusPairTest {
 protected:
  void TearDown() override {
    stop_ = true;
    if (spinner_.joinable()) spinner_.join();
    server.reset();
    bridge.reset();
    std::filesystem::remove_all(web_root_);
  }
  /// Starts the bridge on the reader side with `options` (port and web root set here).
  void start_bridge(viewer::ServerOptions options = {}) {
    web_root_ = std::filesystem::temp_directory_path() / ("msk-viewer-test-" + partition());
    std::filesystem::create_directories(web_root_);
    std::ofstream(web_root_ / "index.html") << "<!doctype html><title>test</title>\n";
    options.port = 0;
    options.web_root = web_root_;
    bridge.emplace(reader_side(), scene, problems);
    server.emplace(scene, problems, options);
    bridge->on_change([this] { server->notify(); });
    spinner_ = std::thread([this] {
      while (!stop_) bridge->spin_once(std::chrono::milliseconds(20));
    });
  }
  /// Starts the bridge, publishes `m`, waits until the bridge follows it, and connects a
  /// browser, which has had the model message when this returns.
  std::unique_ptr<viewer::ViewerClient> browser_on(const model::PatientModel& m, viewer::ServerOptions options = {},
                                                   viewer::ViewerClientOptions client = {}) {
    start_bridge(std::move(options));
    publish_model(m);
    EXPECT_TRUE(wait_until([&] { return scene.revision() == m.revision; }, kWait)) << "the bridge got no model";
    auto browser = std::make_unique<viewer::ViewerClient>("127.0.0.1", server->port(), client);
    EXPECT_TRUE(next_parsed(*browser)) << "no model message";
    return browser;
  }
  void publish_model(const model::PatientModel& m) {
    publisher_.emplace(writer_side());
    publisher_->publish(m);
  }
  /// The next message of `client`, parsed (its bytes kept by the fixture).
  std::optional<viewer::ParsedMessage> next_parsed(viewer::ViewerClient& client,
                                                   std::chrono::milliseconds timeout = kWait) {
    auto m = client.next(timeout);
    if (!m) return std::nullopt;
    kept_.push_back(std::move(m->bytes));
    return viewer::parse_message(std::as_bytes(std::span(kept_.back().data(), kept_.back().size())));
  }
  /// Receives messages into `out` until `done` holds for one; false on timeout.
  bool receive_until(viewer::ViewerClient& client, std::vector<viewer::ParsedMessage>& out,
                     const std::function<bool(const viewer::ParsedMessage&)>& done) {
    const auto end = std::chrono::steady_clock::now() + kWait;
    while (std::chrono::steady_clock::now() < end) {
      auto m = next_parsed(client, std::chrono::milliseconds(500));
      if (!m) continue;
      out.push_back(*m);
      if (done(out.back())) return true;
    }
    return false;
  }

  viewer::Scene scene;
  viewer::ProblemLog problems;
  std::optional<viewer::ViewerBridge> bridge;
  std::optional<viewer::ViewerServer> server;

 private:
  std::optional<model::ModelPublisher> publisher_;
  std::filesystem::path web_root_;
  std::deque<std::string> kept_;
  std::atomic<bool> stop_{false};
  std::thread spinner_;
};

}  // namespace msk::testing
