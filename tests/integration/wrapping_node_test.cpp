// The wrapping service's bus node in-process, across vendors: a client publishes the phantom
// model and region poses of a hip sweep; the node publishes every muscle's lines of action
// and deformed surface per frame. A frame with a bad pose gives named errors and the next
// frames flow again. On the LHDL hip, muscle–muscle impenetrability keeps the iliacus and the
// psoas out of each other's latest surfaces. In the lossless stream mode every frame of a
// burst is deformed, none superseded.
#include <harness/bus_fixture.hpp>

#include <atlas/manifest.hpp>
#include <io/vtp.hpp>
#include <model/joint_angles.hpp>
#include <model/kinematics.hpp>
#include <model_bus/model_bus.hpp>
#include <model/muscle_share.hpp>
#include <model/phantom.hpp>
#include <wrapping_node/series_writer.hpp>
#include <wrapping_node/wrapping_node.hpp>
#include <wrapping/moment_arms.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <numbers>

namespace {

using namespace msk::testing;
using namespace msk;

using WrappingNodeOnBus = BusPairTest;

wire::RegionPoses poses_at(const model::PatientModel& m, uint64_t frame, double flexion_deg) {
  const auto motions = model::region_motions(m, {{"hip_flexion_r", flexion_deg * std::numbers::pi / 180}});
  wire::RegionPoses out{.subject = m.subject,
                        .header = {.frame_index = frame, .source_stamp_ns = 1, .model_revision = m.revision}};
  for (size_t i = 0; i < m.regions.size(); ++i) {
    const auto& p = motions[i];
    out.poses.push_back({.region = m.regions[i].name,
                         .transform = {.q = {p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()},
                                       .t = {p.translation.x(), p.translation.y(), p.translation.z()}}});
  }
  return out;
}

struct Client {
  model::ModelPublisher models;
  bus::Writer<wire::RegionPoses> poses;
  bus::Reader<wire::LineOfActionPaths> lines;
  bus::Reader<wire::DeformedMesh> meshes;
  std::map<std::pair<std::string, uint64_t>, wire::LineOfActionPaths> got_lines;
  std::map<std::pair<std::string, uint64_t>, wire::DeformedMesh> got_meshes;
  explicit Client(bus::Participant& p)
      : models(p),
        poses(p, wrapping::topics::regions, bus::QosProfile::stream, 64),
        lines(p, wrapping::topics::lines, bus::QosProfile::stream, 256),
        meshes(p, wrapping::topics::meshes, bus::QosProfile::stream, 256) {}
  void drain() {
    while (auto s = lines.try_take()) got_lines[{s->data.muscle, s->data.header.frame_index}] = s->data;
    while (auto s = meshes.try_take()) got_meshes[{s->data.muscle, s->data.header.frame_index}] = s->data;
  }
};

TEST_P(WrappingNodeOnBus, LinesAndDeformedMusclesForEveryFrame) {
  const auto m = model::make_phantom_model();
  Client client(writer_side());
  wrapping::WrappingNode node(reader_side(), {});
  // The surfaces also go to a VTP series, written on the series writer's own thread.
  const auto series_dir = std::filesystem::temp_directory_path() / ("msk-wrapping-series-" + unique_partition());
  std::filesystem::remove_all(series_dir);
  wrapping::SeriesWriter series(series_dir, 100);
  node.on_mesh([&](const wrapping::MuscleResult& r) { series.add(r, node.model()); });
  client.models.publish(m);
  ASSERT_TRUE(client.poses.wait_for_matched(1, kWait));
  ASSERT_TRUE(node.wait_for_sources(1, kWait));
  ASSERT_TRUE(wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)), node.has_model(); }, kWait));
  const int frames = 12;
  // One frame at a time, each deformed before the next: nothing is dropped.
  for (int f = 0; f < frames; ++f) {
    client.poses.write(poses_at(m, static_cast<uint64_t>(f), 5.0 * f));
    ASSERT_TRUE(wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)) > 0; }, kWait));
    ASSERT_TRUE(node.wait_idle(kWait));
  }
  const size_t expected = m.muscles.size() * frames;
  ASSERT_TRUE(wait_until(
      [&] { return client.drain(), client.got_lines.size() >= expected && client.got_meshes.size() >= expected; },
      kWait))
      << client.got_lines.size() << " line sets, " << client.got_meshes.size() << " meshes; " << node.last_error();
  for (const auto& [key, mesh] : client.got_meshes) {
    const auto* part = m.find_mesh(m.find_muscle(key.first)->mesh_part);
    EXPECT_EQ(mesh.vertices.size(), static_cast<size_t>(3 * part->mesh.vertices.rows()));
    EXPECT_LT(std::abs(mesh.diagnostics.volume_error_percent), 0.05) << key.first << " frame " << key.second;
    EXPECT_LT(mesh.diagnostics.attachment_drift, 1e-4) << key.first << " frame " << key.second;
  }
  // Each line carries its moment arms about the hip's three coordinates (the phantom's
  // muscles cross the hip), as the moment arm solver gives them at the frame's pose.
  wrapping::LineOfActionSolver lines(m);
  const wrapping::MomentArmSolver arms(m);
  for (const auto& [key, l] : client.got_lines) {
    ASSERT_FALSE(l.lines.empty());
    EXPECT_GT(l.lines[0].length, 0.05);
    EXPECT_EQ(l.lines[0].moment_arm_coordinates,
              (std::vector<std::string>{"hip_flexion_r", "hip_adduction_r", "hip_rotation_r"}));
    if (key.second != 6) continue;
    const auto motions = model::region_motions(m, {{"hip_flexion_r", 30.0 * std::numbers::pi / 180}});
    const auto q = model::coordinate_values(m, motions);
    const auto& solved = lines.solve(motions, q);
    for (const auto& mu : solved)
      if (mu.muscle == key.first) {
        const auto r = arms.moment_arms(mu.lines[0], motions, q);
        ASSERT_EQ(l.lines[0].moment_arms.size(), 3u);
        for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(l.lines[0].moment_arms[k], r[k], 1e-6) << key.first << " " << k;
      }
  }
  EXPECT_EQ(node.counters().muscle_errors, 0u) << node.last_error();
  EXPECT_EQ(node.counters().meshes_dropped, 0u);
  // Every surface is in its muscle's series, as published (the bus carries single precision).
  series.finish();
  EXPECT_EQ(series.last_error(), "");
  for (const auto& mu : m.muscles) {
    const auto entries = io::read_pvd(series_dir / (mu.name + ".pvd"));
    ASSERT_EQ(entries.size(), static_cast<size_t>(frames)) << mu.name;
    const auto written = io::read_vtp(series_dir / entries[6].file);
    const auto& published = client.got_meshes.at({mu.name, 6}).vertices;
    ASSERT_EQ(static_cast<size_t>(written.mesh.vertices.size()), published.size()) << mu.name;
    for (Eigen::Index i = 0; i < written.mesh.vertices.rows(); ++i)
      for (int k = 0; k < 3; ++k)
        ASSERT_NEAR(written.mesh.vertices(i, k), published[static_cast<size_t>(3 * i + k)], 1e-6) << mu.name;
  }
  std::filesystem::remove_all(series_dir);
}

// A burst of frames, all at once: live, the muscle workers keep only the newest (drops are
// counted); lossless (both participants in the lossless stream mode), every frame of every
// muscle is deformed and published, in order, none dropped.
TEST_P(WrappingNodeOnBus, LosslessDeformsEveryFrameOfABurst) {
  const auto m = model::make_phantom_model();
  const int frames = 60;
  for (const auto mode : {bus::StreamMode::live, bus::StreamMode::lossless}) {
    const auto partition = unique_partition();
    bus::Participant writer(test_options(GetParam().writer, partition, mode)),
        reader(test_options(GetParam().reader, partition, mode));
    Client client(writer);
    wrapping::WrappingNode node(reader, {});
    client.models.publish(m);
    ASSERT_TRUE(client.poses.wait_for_matched(1, kWait));
    ASSERT_TRUE(node.wait_for_sources(1, kWait));
    ASSERT_TRUE(wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)), node.has_model(); }, kWait));
    for (int f = 0; f < frames; ++f) client.poses.write(poses_at(m, static_cast<uint64_t>(f), f));
    const size_t expected = m.muscles.size() * frames;
    std::vector<uint64_t> order;
    wait_until(
        [&] {
          node.spin_once(std::chrono::milliseconds(5));
          while (auto s = client.meshes.try_take()) {
            if (s->data.muscle == m.muscles[0].name) order.push_back(s->data.header.frame_index);
            client.got_meshes[{s->data.muscle, s->data.header.frame_index}] = s->data;
          }
          return node.counters().frames_in == static_cast<uint64_t>(frames) && node.wait_idle(kWait) &&
                 client.got_meshes.size() + node.counters().meshes_dropped >= expected;
        },
        kWait);
    const auto c = node.counters();
    if (mode == bus::StreamMode::live) {
      EXPECT_GT(c.meshes_dropped, 0u) << "a burst the workers kept up with shows nothing";
      continue;
    }
    EXPECT_EQ(client.got_meshes.size(), expected) << node.last_error();
    EXPECT_EQ(c.meshes_dropped, 0u);
    EXPECT_TRUE(std::is_sorted(order.begin(), order.end()));
    EXPECT_EQ(order.size(), static_cast<size_t>(frames));
  }
}

// Lossless, no frame may come before the node listens: it says starting until its reader of
// the poses has matched a writer, so a supervisor starts the source after it.
TEST_P(WrappingNodeOnBus, LosslessItIsReadyOnlyOnceAPosesWriterMatched) {
  const auto m = model::make_phantom_model();
  const auto partition = unique_partition();
  bus::Participant writer(test_options(GetParam().writer, partition, bus::StreamMode::lossless)),
      reader(test_options(GetParam().reader, partition, bus::StreamMode::lossless));
  model::ModelPublisher models(writer);
  wrapping::WrappingNode node(reader, {});
  models.publish(m);
  ASSERT_TRUE(wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)), node.has_model(); }, kWait));
  EXPECT_EQ(node.report().state, runtime::State::starting);
  EXPECT_NE(node.report().message.find("lossless: waiting for a writer of motion/regions"), std::string::npos)
      << node.report().message;
  bus::Writer<wire::RegionPoses> poses(writer, bus::topics::regions, bus::QosProfile::stream, 64);
  EXPECT_TRUE(wait_until(
      [&] { return node.spin_once(std::chrono::milliseconds(5)), node.report().state == runtime::State::ready; },
      kWait))
      << node.report().message;
}

TEST_P(WrappingNodeOnBus, ABadPoseIsNamedAndTheNextFramesFlow) {
  const auto m = model::make_phantom_model();
  Client client(writer_side());
  wrapping::WrappingNode node(reader_side(), {.deform = false});
  client.models.publish(m);
  ASSERT_TRUE(client.poses.wait_for_matched(1, kWait));
  ASSERT_TRUE(node.wait_for_sources(1, kWait));
  ASSERT_TRUE(wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)), node.has_model(); }, kWait));
  auto bad = poses_at(m, 0, 10);
  bad.poses[1].transform.t[0] = std::nan("");
  client.poses.write(bad);
  auto missing = poses_at(m, 1, 10);
  missing.poses.pop_back();  // no femur pose at all
  client.poses.write(missing);
  client.poses.write(poses_at(m, 2, 10));
  ASSERT_TRUE(wait_until(
      [&] {
        return node.spin_once(std::chrono::milliseconds(5)), client.drain(),
               client.got_lines.size() >= m.muscles.size();
      },
      kWait));
  for (const auto& mu : m.muscles) {
    EXPECT_EQ(client.got_lines.count({mu.name, 0}), 0u);
    EXPECT_EQ(client.got_lines.count({mu.name, 1}), 0u);
    EXPECT_EQ(client.got_lines.count({mu.name, 2}), 1u) << mu.name;
  }
  EXPECT_GE(node.counters().muscle_errors, 2 * m.muscles.size());
  EXPECT_NE(node.last_error().find("femur_r"), std::string::npos) << node.last_error();
}

// Two shards of the muscles on the bus: together they publish every muscle's lines and surface
// of every frame exactly once, each only its own share, and each says which share in status.
TEST_P(WrappingNodeOnBus, TwoShardsTogetherPublishWhatOneNodeDoes) {
  const auto m = model::make_phantom_model();
  ASSERT_GE(m.muscles.size(), 2u);
  Client client(writer_side());
  wrapping::WrappingNode first(reader_side(), {.share = model::MuscleShare::shard(1, 2)});
  wrapping::WrappingNode second(reader_side(), {.share = model::MuscleShare::shard(2, 2)});
  std::mutex mutex;
  std::map<std::pair<std::string, uint64_t>, int> published;  // by either shard
  std::map<std::string, int> shard_of;
  for (auto [node, index] : {std::pair{&first, 1}, std::pair{&second, 2}})
    node->on_mesh([&, shard = index](const wrapping::MuscleResult& r) {
      std::lock_guard lock(mutex);
      ++published[{r.muscle, r.frame_index}];
      shard_of[r.muscle] = shard;
    });
  client.models.publish(m);
  ASSERT_TRUE(client.poses.wait_for_matched(2, kWait));
  ASSERT_TRUE(first.wait_for_sources(1, kWait) && second.wait_for_sources(1, kWait));
  auto spin = [&] {
    return first.spin_once(std::chrono::milliseconds(2)) + second.spin_once(std::chrono::milliseconds(2));
  };
  ASSERT_TRUE(wait_until([&] { return spin(), first.has_model() && second.has_model(); }, kWait));
  const int frames = 4;
  for (int f = 0; f < frames; ++f) {
    client.poses.write(poses_at(m, static_cast<uint64_t>(f), 10.0 * f));
    int handled = 0;
    ASSERT_TRUE(wait_until([&] { return handled += spin(), handled >= 2; }, kWait));
    ASSERT_TRUE(first.wait_idle(kWait) && second.wait_idle(kWait));
  }
  const size_t expected = m.muscles.size() * frames;
  ASSERT_TRUE(wait_until(
      [&] { return client.drain(), client.got_lines.size() >= expected && client.got_meshes.size() >= expected; },
      kWait))
      << client.got_lines.size() << " line sets, " << client.got_meshes.size() << " meshes";
  std::lock_guard lock(mutex);
  for (const auto& mu : m.muscles)
    for (uint64_t f = 0; f < frames; ++f) {
      EXPECT_EQ((published[{mu.name, f}]), 1) << mu.name << " frame " << f;
      EXPECT_EQ(client.got_lines.count({mu.name, f}), 1u) << mu.name << " frame " << f;
    }
  EXPECT_EQ(first.counters().line_sets_out + second.counters().line_sets_out, expected);
  EXPECT_GT(first.counters().meshes_out, 0u);
  EXPECT_GT(second.counters().meshes_out, 0u);
  for (const auto& [muscle, index] : shard_of) {
    std::vector<std::string> names;
    for (const auto& mu : m.muscles) names.push_back(mu.name);
    EXPECT_EQ(index, model::shard_of(muscle, names, 2)) << muscle;
  }
  EXPECT_NE(first.report().message.find("shard 1/2"), std::string::npos) << first.report().message;
  EXPECT_NE(second.report().message.find("shard 2/2"), std::string::npos) << second.report().message;
}

std::filesystem::path data_root() {
  if (const char* d = std::getenv("MSK_DATA_ROOT")) return d;
  return std::filesystem::path(__FILE__).parent_path() / "../../../shared/data";
}

// Two frames at 60° flexion: at the second every muscle keeps out of its neighbours' surfaces
// (of the first frame, or of the second when the neighbour finished it first). The psoas, which its own solve puts
// inside the iliacus, ends with at most 0.5 % of its vertices in a neighbour.
TEST_P(WrappingNodeOnBus, NeighbouringMusclesKeepOutOfEachOther) {
  const auto m = atlas::resolve_manifest(
      std::filesystem::path(__FILE__).parent_path() / "../../atlas/lhdl_hip.textproto", {.data_root = data_root()});
  Client client(writer_side());
  wrapping::WrappingNode node(reader_side(), {.muscle_impenetrability = true});
  std::mutex mutex;
  std::map<std::pair<std::string, uint64_t>, wrapping::MuscleResult> results;
  node.on_mesh([&](const wrapping::MuscleResult& r) {
    std::lock_guard lock(mutex);
    results[{r.muscle, r.frame_index}] = r;
  });
  client.models.publish(m);
  ASSERT_TRUE(client.poses.wait_for_matched(1, kWait));
  ASSERT_TRUE(node.wait_for_sources(1, kWait));
  ASSERT_TRUE(wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)), node.has_model(); }, kWait));
  for (uint64_t f = 0; f < 2; ++f) {
    client.poses.write(poses_at(m, f, 60));
    ASSERT_TRUE(wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)) > 0; }, kWait));
    ASSERT_TRUE(node.wait_idle(kWait));
  }
  std::lock_guard lock(mutex);
  for (const char* name : {"psoas_r", "iliacus_r"}) {
    const auto &first = results.at({name, 0}), second = results.at({name, 1});
    ASSERT_TRUE(first.error.empty() && second.error.empty()) << first.error << second.error;
    const auto n = double(second.frame->vertices.rows());
    EXPECT_LE(second.frame->penetrating_vertices, 0.005 * n) << name;
    EXPECT_LT(std::abs(second.frame->volume_error_percent), 0.05) << name;
    if (std::string(name) == "psoas_r") {
      EXPECT_GT(second.frame->penetrating_before, 0) << "the psoas must enter first";
    }
  }
  EXPECT_EQ(node.counters().muscle_errors, 0u) << node.last_error();
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, WrappingNodeOnBus, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
