// describe_recording (streams, time span, message count of indexed and scanned files) and
// summarise_recording + format_summary (per-topic counts, writers, rate, bytes, notes).
#include <recorder/bag_writer.hpp>
#include <recorder/recording.hpp>

#include <mcap/reader.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "recorder/recorder_test_support.hpp"
#include "support/temp_dir.hpp"

namespace {

using msk::recorder::BagWriter;

constexpr int64_t t0 = 1'700'000'000'000'000'000;
constexpr int64_t ms = 1'000'000;

/// markers: 101 samples 10 ms apart (100 Hz) of 100 bytes from one writer; meshes: 4 samples
/// 1 s apart of 1000 bytes, from two writers. Split by hand after `split_after` samples
/// (0: one file). Returns the files.
std::vector<std::filesystem::path> write_recording(const std::filesystem::path& first, size_t split_after = 0,
                                                   uint64_t chunk_size = 4u << 20) {
  BagWriter bag({.path = first, .compression = mcap::Compression::none, .chunk_size = chunk_size});
  auto best = recorder_test::stream("motion/markers", "msk::MarkerFrame", 1);
  best.qos.reliability = bus::Reliability::best_effort;
  const uint32_t markers = bag.add_stream(best);
  auto model = recorder_test::stream("model/meshes", "msk::MeshPart", 2);
  model.qos.durability = bus::Durability::transient_local;
  const uint32_t mesh_a = bag.add_stream(model);
  model.writer = recorder_test::guid(3);
  const uint32_t mesh_b = bag.add_stream(model);
  std::vector<msk::recorder::RecordedSample> all;
  for (uint32_t i = 0; i <= 100; ++i) all.push_back(recorder_test::sample(markers, t0 + i * 10 * ms, i + 1, 100));
  for (uint32_t i = 0; i < 4; ++i)
    all.push_back(recorder_test::sample(i % 2 ? mesh_b : mesh_a, t0 + 5 * ms + i * 1000 * ms, i + 1, 1000));
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.receive_ns < b.receive_ns; });
  for (size_t i = 0; i < all.size(); ++i) {
    if (split_after > 0 && i == split_after) bag.split();
    bag.write(all[i]);
  }
  bag.close();
  return bag.files();
}

constexpr int64_t t_end = t0 + 3005 * ms;  // the last mesh sample
constexpr uint64_t total = 105;

TEST(recorder_describe, IndexedFiles) {
  msk::test_data::TempDir dir("msk-recorder-");
  for (size_t split_after : {size_t{0}, size_t{30}}) {
    SCOPED_TRACE("split after " + std::to_string(split_after));
    const auto files = write_recording(dir / ("d" + std::to_string(split_after) + ".mcap"), split_after);
    ASSERT_EQ(files.size(), split_after ? 2u : 1u);
    const auto extent = msk::recorder::describe_recording(files);
    EXPECT_EQ(extent.start_ns, t0);
    EXPECT_EQ(extent.end_ns, t_end);
    EXPECT_EQ(extent.messages, total);
    ASSERT_EQ(extent.streams.size(), 3u);
    EXPECT_EQ(extent.streams[0].topic, "motion/markers");
    EXPECT_EQ(extent.streams[0].qos.reliability, bus::Reliability::best_effort);
  }
}

TEST(recorder_describe, EmptyRecording) {
  msk::test_data::TempDir dir("msk-recorder-");
  { BagWriter bag({.path = dir / "e.mcap"}); }
  const auto extent = msk::recorder::describe_recording({dir / "e.mcap"});
  EXPECT_EQ(extent.start_ns, 0);
  EXPECT_EQ(extent.end_ns, 0);
  EXPECT_EQ(extent.messages, 0u);
  EXPECT_TRUE(extent.streams.empty());
}

/// A copy of `file` cut in the middle of its last chunk; returns the messages of the
/// complete chunks before the cut and the last receive time among them.
uint64_t cut_copy(const std::filesystem::path& file, const std::filesystem::path& copy, uint64_t& last_ns) {
  const mcap::Reader reader(file);
  const auto& chunks = reader.summary().chunk_indexes;
  uint64_t cut = 0;
  for (const auto& c : chunks) cut = std::max(cut, c.chunk_start_offset + c.chunk_length / 2);
  recorder_test::write_bytes(copy, recorder_test::read_bytes(file), cut);
  uint64_t n = 0;
  last_ns = 0;
  mcap::scan(copy, [&](const mcap::Channel&, const mcap::Message& m) {
    ++n;
    last_ns = std::max<uint64_t>(last_ns, m.log_time);
  });
  return n;
}

TEST(recorder_describe, UnindexedFile) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto files = write_recording(dir / "u.mcap", 0, 2048);
  const auto cut = dir / "u_cut.mcap";
  uint64_t last_ns = 0;
  const uint64_t n = cut_copy(files[0], cut, last_ns);
  ASSERT_GT(n, 10u);
  ASSERT_LT(n, total);
  const auto extent = msk::recorder::describe_recording({cut});
  EXPECT_EQ(extent.start_ns, t0);
  EXPECT_EQ(extent.end_ns, static_cast<int64_t>(last_ns));
  EXPECT_EQ(extent.messages, n);
  EXPECT_EQ(extent.streams.size(), 3u);  // every channel record precedes its first chunk
}

const msk::recorder::TopicSummary* topic(const msk::recorder::RecordingSummary& s, const std::string& name) {
  for (const auto& t : s.topics)
    if (t.topic == name) return &t;
  return nullptr;
}

TEST(recorder_summary, PerTopicCountsWritersRateAndBytes) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto files = write_recording(dir / "s.mcap", 50);
  const auto sum = msk::recorder::summarise_recording(files);
  EXPECT_EQ(sum.files, files);
  EXPECT_EQ(sum.messages, total);
  EXPECT_EQ(sum.bytes, 101u * 100 + 4u * 1000);
  EXPECT_EQ(sum.file_bytes, std::filesystem::file_size(files[0]) + std::filesystem::file_size(files[1]));
  EXPECT_EQ(sum.chunks, 2u);
  EXPECT_EQ(sum.start_ns, t0);
  EXPECT_EQ(sum.end_ns, t_end);
  EXPECT_TRUE(sum.notes.empty());
  ASSERT_EQ(sum.topics.size(), 2u);
  EXPECT_EQ(sum.topics[0].topic, "model/meshes");  // by topic name
  EXPECT_EQ(sum.topics[1].topic, "motion/markers");

  const auto* markers = topic(sum, "motion/markers");
  ASSERT_NE(markers, nullptr);
  EXPECT_EQ(markers->type_name, "msk::MarkerFrame");
  EXPECT_EQ(markers->messages, 101u);
  EXPECT_EQ(markers->writers, 1u);
  EXPECT_EQ(markers->bytes, 101u * 100);
  EXPECT_EQ(markers->first_ns, t0);
  EXPECT_EQ(markers->last_ns, t0 + 1000 * ms);
  EXPECT_NEAR(markers->rate_hz(), 100.0, 1e-6);
  EXPECT_EQ(markers->reliability, "best_effort");
  EXPECT_EQ(markers->durability, "volatile");

  const auto* meshes = topic(sum, "model/meshes");
  ASSERT_NE(meshes, nullptr);
  EXPECT_EQ(meshes->type_name, "msk::MeshPart");
  EXPECT_EQ(meshes->messages, 4u);
  EXPECT_EQ(meshes->writers, 2u);
  EXPECT_EQ(meshes->bytes, 4000u);
  EXPECT_NEAR(meshes->rate_hz(), 1.0, 1e-9);
  EXPECT_EQ(meshes->reliability, "reliable");
  EXPECT_EQ(meshes->durability, "transient_local");

  const std::string text = msk::recorder::format_summary(sum);
  EXPECT_NE(text.find("file:      " + files[0].string()), std::string::npos) << text;
  EXPECT_NE(text.find("file:      " + files[1].string()), std::string::npos) << text;
  EXPECT_NE(text.find("messages:  105 in 2 chunks"), std::string::npos) << text;
  EXPECT_NE(text.find("topics:    2"), std::string::npos) << text;
  EXPECT_NE(text.find("duration:  3.005 s"), std::string::npos) << text;
  EXPECT_NE(text.find("100.00"), std::string::npos) << text;
  EXPECT_NE(text.find("best_effort, volatile"), std::string::npos) << text;
  EXPECT_NE(text.find("reliable, transient_local"), std::string::npos) << text;
  EXPECT_EQ(text.find("note:"), std::string::npos) << text;
}

TEST(recorder_summary, RateNeedsTwoMessagesAndASpan) {
  msk::recorder::TopicSummary t{.messages = 1, .first_ns = 5, .last_ns = 5};
  EXPECT_EQ(t.rate_hz(), 0.0);
  t.messages = 3;
  EXPECT_EQ(t.rate_hz(), 0.0);
  t.last_ns = 5 + 2'000'000'000;
  EXPECT_NEAR(t.rate_hz(), 1.0, 1e-12);
}

TEST(recorder_summary, FileWithoutSummaryGetsANote) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto files = write_recording(dir / "n.mcap", 0, 2048);
  const auto cut = dir / "n_cut.mcap";
  uint64_t last_ns = 0;
  const uint64_t n = cut_copy(files[0], cut, last_ns);
  ASSERT_LT(n, total);
  const auto sum = msk::recorder::summarise_recording({cut});
  EXPECT_EQ(sum.messages, n);
  EXPECT_EQ(sum.end_ns, static_cast<int64_t>(last_ns));
  ASSERT_EQ(sum.notes.size(), 1u);
  EXPECT_NE(sum.notes[0].find("no summary"), std::string::npos) << sum.notes[0];
  const std::string text = msk::recorder::format_summary(sum);
  EXPECT_NE(text.find("note: " + cut.string() + " has no summary"), std::string::npos) << text;
}

}  // namespace
