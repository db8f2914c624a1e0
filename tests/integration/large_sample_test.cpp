// Large samples: a 4 MB mesh, the late-joining reader of a transient-local model part, keep-all
// streams of large samples and a reader's long backlog.
#include <harness/bus_fixture.hpp>

#include <bus/reader.hpp>
#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#include <map>
#include <numeric>
#include <thread>

namespace {

using namespace msk::testing;

msk::wire::MeshPart big_mesh(size_t bytes) {
  msk::wire::MeshPart m;
  m.subject = "phantom";
  m.part = "femur_r";
  m.revision = 3;
  m.kind = msk::wire::PartKind::PART_BONE;
  m.region = "femur_r";
  const size_t floats = bytes / sizeof(float) / 4 * 3;
  m.vertices.resize(floats);
  for (size_t i = 0; i < floats; ++i)
    m.vertices[i] = static_cast<float>(i % 1000) * 1e-3f + static_cast<float>(i) * 1e-7f;
  m.triangles.resize(bytes / sizeof(uint32_t) / 4);
  for (size_t i = 0; i < m.triangles.size(); ++i) m.triangles[i] = static_cast<uint32_t>(i * 7 % (floats / 3));
  return m;
}

using LargeSample = BusPairTest;

TEST_P(LargeSample, FourMegabyteMeshArrivesIntact) {
  bus::Writer<msk::wire::MeshPart> writer(writer_side(), "model/meshes", bus::QosProfile::model);
  bus::Reader<msk::wire::MeshPart> reader(reader_side(), "model/meshes", bus::QosProfile::model);
  ASSERT_TRUE(writer.wait_for_matched(1, kWait));
  const auto mesh = big_mesh(4u << 20);
  writer.write(mesh);
  auto r = reader.take(std::chrono::seconds(30));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->data.vertices.size(), mesh.vertices.size());
  EXPECT_TRUE(r->data == mesh);
}

TEST_P(LargeSample, LateJoinerGetsTransientLocalModel) {
  bus::Writer<msk::wire::MeshPart> writer(writer_side(), "model/meshes", bus::QosProfile::model);
  auto mesh = big_mesh(64u << 10);
  writer.write(mesh);
  mesh.part = "tibia_r";
  writer.write(mesh);
  // The reader joins after both instances were published.
  bus::Reader<msk::wire::MeshPart> reader(reader_side(), "model/meshes", bus::QosProfile::model);
  std::vector<std::string> parts;
  while (parts.size() < 2) {
    auto r = reader.take(kWait);
    ASSERT_TRUE(r.has_value()) << "late joiner got " << parts.size() << " of 2 model parts";
    parts.push_back(r->data.part);
  }
  std::sort(parts.begin(), parts.end());
  EXPECT_EQ(parts, (std::vector<std::string>{"femur_r", "tibia_r"}));
}

/// Frame i of ten markers, each at (i, i, i).
msk::wire::MarkerFrame marker_frame(uint64_t i) {
  msk::wire::MarkerFrame f{.subject = "phantom", .header = {.frame_index = i, .source_stamp_ns = bus::now_ns()}};
  f.positions.assign(30, static_cast<float>(i));
  f.valid.assign(10, true);
  return f;
}

TEST_P(LargeSample, StreamDeliversFramesInOrder) {
  bus::Writer<msk::wire::MarkerFrame> writer(writer_side(), "motion/markers", bus::QosProfile::stream, 64);
  bus::Reader<msk::wire::MarkerFrame> reader(reader_side(), "motion/markers", bus::QosProfile::stream, 64);
  ASSERT_TRUE(writer.wait_for_matched(1, kWait));
  ASSERT_TRUE(reader.wait_for_matched(1, kWait));
  constexpr uint64_t kFrames = 50;
  for (uint64_t i = 0; i < kFrames; ++i) writer.write(marker_frame(i));
  std::vector<uint64_t> frames;
  while (auto r = reader.take(std::chrono::seconds(5))) {
    frames.push_back(r->data.header.frame_index);
    if (r->data.header.frame_index == kFrames - 1) break;
  }
  ASSERT_FALSE(frames.empty());
  EXPECT_TRUE(std::is_sorted(frames.begin(), frames.end()));
  EXPECT_EQ(frames.back(), kFrames - 1);
  EXPECT_EQ(frames.size(), kFrames) << "first frame received: " << frames.front();
}

// A keep-all stream of large samples over several instances, written as fast as the writer
// lets it: nothing lost, each instance in order (a writer bounds what it has in flight).
TEST_P(LargeSample, KeepAllStreamOfSeveralInstancesLosesNothing) {
  const auto qos = bus::keep_all(bus::qos_for(bus::QosProfile::stream));
  bus::Writer<msk::wire::MeshPart> writer(writer_side(), "muscle/surfaces", qos);
  bus::Reader<msk::wire::MeshPart> reader(reader_side(), "muscle/surfaces", qos);
  ASSERT_TRUE(writer.wait_for_matched(1, kWait));
  ASSERT_TRUE(reader.wait_for_matched(1, kWait));
  const std::vector<std::string> parts{"gluteus_maximus", "gluteus_medius", "iliacus"};
  constexpr uint32_t kRevisions = 30;
  auto mesh = big_mesh(540u << 10);
  // A Cyclone reader may drop a Fast DDS writer's first samples even once both sides have
  // matched (docs/interop.md, "Start-up loss"): that is not this test's subject. Primers go
  // out until one arrives; the counted stream starts after.
  mesh.part = "primer";
  ASSERT_TRUE(wait_until(
      [&] {
        writer.write(mesh);
        return reader.take(std::chrono::milliseconds(20)).has_value();
      },
      kWait));
  std::thread write([&] {
    for (uint32_t r = 0; r < kRevisions; ++r)
      for (const auto& p : parts) {
        mesh.part = p;
        mesh.revision = r;
        writer.write(mesh);
      }
  });
  std::map<std::string, std::vector<uint32_t>> got;
  size_t n = 0;
  while (n < parts.size() * kRevisions) {
    auto r = reader.take(std::chrono::seconds(30));
    if (!r) break;
    if (r->data.part == "primer") continue;
    EXPECT_EQ(r->data.vertices.size(), mesh.vertices.size());
    got[r->data.part].push_back(r->data.revision);
    ++n;
  }
  write.join();
  std::vector<uint32_t> all(kRevisions);
  std::iota(all.begin(), all.end(), 0u);
  for (const auto& p : parts) EXPECT_EQ(got[p], all) << p;
}

// A reader that takes nothing while a keep-all stream arrives, then takes it all: every frame,
// in order (Fast DDS readers move a long backlog out of the DDS history as it arrives).
TEST_P(LargeSample, KeepAllBacklogIsTakenWholeAndInOrder) {
  const auto qos = bus::keep_all(bus::qos_for(bus::QosProfile::stream));
  bus::Writer<msk::wire::MarkerFrame> writer(writer_side(), "motion/markers", qos);
  bus::Reader<msk::wire::MarkerFrame> reader(reader_side(), "motion/markers", qos);
  ASSERT_TRUE(writer.wait_for_matched(1, kWait));
  ASSERT_TRUE(reader.wait_for_matched(1, kWait));
  constexpr uint64_t kFrames = 2000;
  // As above: primers (frame kFrames) until one arrives, so the start-up loss stays out.
  ASSERT_TRUE(wait_until(
      [&] {
        writer.write(marker_frame(kFrames));
        return reader.take(std::chrono::milliseconds(20)).has_value();
      },
      kWait));
  while (reader.try_take()) {
  }
  for (uint64_t i = 0; i < kFrames; ++i) writer.write(marker_frame(i));
  ASSERT_TRUE(writer.wait_for_acknowledgments(std::chrono::seconds(30)));
  std::vector<uint64_t> frames;
  while (auto r = reader.take(std::chrono::seconds(5))) {
    if (r->data.header.frame_index == kFrames) continue;  // a late primer
    EXPECT_EQ(r->data.positions.front(), static_cast<float>(r->data.header.frame_index));
    frames.push_back(r->data.header.frame_index);
    if (frames.size() == kFrames) break;
  }
  std::vector<uint64_t> all(kFrames);
  std::iota(all.begin(), all.end(), uint64_t{0});
  EXPECT_EQ(frames, all);
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, LargeSample, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
