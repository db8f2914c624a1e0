// The wrapping service's bus node in-process, across vendors: a client publishes the phantom
// model and region poses of a hip sweep; the node publishes every muscle's lines of action
// and deformed surface per frame. A frame with a bad pose gives named errors and the next
// frames flow again. On the LHDL hip, muscle–muscle impenetrability keeps the iliacus and the
// psoas out of each other's latest surfaces.
#include <harness/bus_fixture.hpp>

#include <atlas/manifest.hpp>
#include <model/kinematics.hpp>
#include <model/model_bus.hpp>
#include <model/phantom.hpp>
#include <node/wrapping_node.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <map>
#include <numbers>

namespace {

using namespace msk::testing;
using namespace msk;

using WrappingNodeOnBus = BusPairTest;

wire::RegionPoses poses_at(const model::PatientModel& m, uint64_t frame, double flexion_deg) {
  const auto motions = model::region_motions(m, {{"hip_flexion_r", flexion_deg * std::numbers::pi / 180}});
  wire::RegionPoses out{.subject = m.subject, .header = {.frame_index = frame, .source_stamp_ns = 1, .model_revision = m.revision}};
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
  ASSERT_TRUE(wait_until([&] { return client.drain(), client.got_lines.size() >= expected && client.got_meshes.size() >= expected; },
                         kWait)) << client.got_lines.size() << " line sets, " << client.got_meshes.size() << " meshes; "
                                 << node.last_error();
  for (const auto& [key, mesh] : client.got_meshes) {
    const auto* part = m.find_mesh(m.find_muscle(key.first)->mesh_part);
    EXPECT_EQ(mesh.vertices.size(), static_cast<size_t>(3 * part->mesh.vertices.rows()));
    EXPECT_LT(std::abs(mesh.diagnostics.volume_error_percent), 0.05) << key.first << " frame " << key.second;
    EXPECT_LT(mesh.diagnostics.attachment_drift, 1e-4) << key.first << " frame " << key.second;
  }
  for (const auto& [key, l] : client.got_lines) {
    ASSERT_FALSE(l.lines.empty());
    EXPECT_GT(l.lines[0].length, 0.05);
  }
  EXPECT_EQ(node.counters().muscle_errors, 0u) << node.last_error();
  EXPECT_EQ(node.counters().meshes_dropped, 0u);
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
      [&] { return node.spin_once(std::chrono::milliseconds(5)), client.drain(), client.got_lines.size() >= m.muscles.size(); },
      kWait));
  for (const auto& mu : m.muscles) {
    EXPECT_EQ(client.got_lines.count({mu.name, 0}), 0u);
    EXPECT_EQ(client.got_lines.count({mu.name, 1}), 0u);
    EXPECT_EQ(client.got_lines.count({mu.name, 2}), 1u) << mu.name;
  }
  EXPECT_GE(node.counters().muscle_errors, 2 * m.muscles.size());
  EXPECT_NE(node.last_error().find("femur_r"), std::string::npos) << node.last_error();
}

std::filesystem::path data_root() {
  if (const char* d = std::getenv("MSK_DATA_ROOT")) return d;
  return std::filesystem::path(__FILE__).parent_path() / "../../../shared/data";
}

// Two frames at 60° flexion: at the second every muscle keeps out of its neighbours' surfaces
// (of the first frame, or of the second when the neighbour finished it first). The psoas, which its own solve puts
// inside the iliacus, ends with at most 0.5 % of its vertices in a neighbour.
TEST_P(WrappingNodeOnBus, NeighbouringMusclesKeepOutOfEachOther) {
  const auto m = atlas::resolve_manifest(std::filesystem::path(__FILE__).parent_path() / "../../atlas/lhdl_hip.textproto",
                                         {.data_root = data_root()});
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
    const auto& first = results.at({name, 0}), second = results.at({name, 1});
    ASSERT_TRUE(first.error.empty() && second.error.empty()) << first.error << second.error;
    const double n = double(second.frame->vertices.rows());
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
