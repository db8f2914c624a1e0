// Large samples: a 4 MB mesh and the late-joining reader of a transient-local model part.
#include <harness/bus_fixture.hpp>

#include <bus/reader.hpp>
#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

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
  for (size_t i = 0; i < floats; ++i) m.vertices[i] = static_cast<float>(i % 1000) * 1e-3f + static_cast<float>(i) * 1e-7f;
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

TEST_P(LargeSample, StreamDeliversFramesInOrder) {
  bus::Writer<msk::wire::MarkerFrame> writer(writer_side(), "motion/markers", bus::QosProfile::stream, 64);
  bus::Reader<msk::wire::MarkerFrame> reader(reader_side(), "motion/markers", bus::QosProfile::stream, 64);
  ASSERT_TRUE(writer.wait_for_matched(1, kWait));
  ASSERT_TRUE(reader.wait_for_matched(1, kWait));
  constexpr uint64_t kFrames = 50;
  for (uint64_t i = 0; i < kFrames; ++i) {
    msk::wire::MarkerFrame f{.subject = "phantom", .header = {.frame_index = i, .source_stamp_ns = bus::now_ns()}};
    f.positions.assign(30, static_cast<float>(i));
    f.valid.assign(10, true);
    writer.write(f);
  }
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

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, LargeSample, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
