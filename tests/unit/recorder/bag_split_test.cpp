// BagWriter splitting: by size (split_bytes) and by receive time (split_duration) into
// files named by split_file_path, each standing alone (its own summary, schemas and the
// channels it uses), listed by recording_files.
#include <recorder/bag_writer.hpp>
#include <recorder/recording.hpp>

#include <mcap/reader.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <set>
#include <string>
#include <vector>

#include "recorder/recorder_test_support.hpp"
#include "support/temp_dir.hpp"

namespace {

using msk::recorder::BagWriter;
using msk::recorder::split_file_path;

TEST(recorder_split, FilePaths) {
  EXPECT_EQ(split_file_path("/a/x.mcap", 0), std::filesystem::path("/a/x.mcap"));
  EXPECT_EQ(split_file_path("/a/x.mcap", 1), std::filesystem::path("/a/x_1.mcap"));
  EXPECT_EQ(split_file_path("/a/x.mcap", 12), std::filesystem::path("/a/x_12.mcap"));
  EXPECT_EQ(split_file_path("x.mcap", 2), std::filesystem::path("x_2.mcap"));
  EXPECT_EQ(split_file_path("/a/x", 1), std::filesystem::path("/a/x_1.mcap"));
  EXPECT_EQ(split_file_path("/a/x.bag", 3), std::filesystem::path("/a/x_3.bag"));
}

/// Checks that `file` opens on its own and has a channel (with schema) for every message.
void expect_stands_alone(const std::filesystem::path& file, std::set<std::string>* topics = nullptr) {
  SCOPED_TRACE(file.string());
  std::unique_ptr<mcap::Reader> reader;
  ASSERT_NO_THROW(reader = std::make_unique<mcap::Reader>(file));
  const mcap::Summary& sum = reader->summary();
  ASSERT_TRUE(sum.statistics.has_value());
  EXPECT_GT(sum.statistics->message_count, 0u);
  std::set<uint16_t> used;
  reader->for_each_message([&](const mcap::Channel& c, const mcap::Message& m) {
    used.insert(m.channel_id);
    if (topics) topics->insert(c.topic);
  });
  for (uint16_t id : used) {
    ASSERT_EQ(sum.channels.count(id), 1u) << "channel " << id;
    const mcap::Channel& c = sum.channels.at(id);
    ASSERT_EQ(sum.schemas.count(c.schema_id), 1u) << "schema of channel " << id;
    EXPECT_EQ(sum.schemas.at(c.schema_id).encoding, "omgidl");
    EXPECT_FALSE(sum.schemas.at(c.schema_id).data.empty());
    EXPECT_EQ(c.metadata.count("dds.writer"), 1u);
  }
  EXPECT_EQ(used.size(), sum.channels.size()) << "only the channels the file uses";
}

TEST(recorder_split, BySizeIntoFilesThatStandAlone) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto first = dir / "x.mcap";
  std::vector<msk::recorder::RecordedSample> samples;
  std::vector<std::filesystem::path> files;
  {
    BagWriter bag(
        {.path = first, .compression = mcap::Compression::none, .chunk_size = 8 * 1024, .split_bytes = 64 * 1024});
    const uint32_t a = bag.add_stream(recorder_test::stream("motion/markers", "msk::MarkerFrame", 1));
    const uint32_t b = bag.add_stream(recorder_test::stream("model/meshes", "msk::MeshPart", 2));
    for (uint32_t i = 0; i < 400; ++i) {
      samples.push_back(recorder_test::sample(i % 3 == 0 ? b : a, 1'000'000'000 + i * 1'000'000ll, i + 1, 1000));
      bag.write(samples.back());
    }
    files = bag.files();
  }
  // 400 kB of payload in files of about 64 kB (a file may pass the limit by one chunk).
  ASSERT_GE(files.size(), 5u);
  for (size_t k = 0; k < files.size(); ++k) {
    EXPECT_EQ(files[k], split_file_path(first, k));
    EXPECT_LE(std::filesystem::file_size(files[k]), 64u * 1024 + 8 * 1024 + 16 * 1024) << files[k];
    std::set<std::string> topics;
    expect_stands_alone(files[k], &topics);
    EXPECT_EQ(topics.size(), 2u) << files[k];
  }
  EXPECT_EQ(files[1], dir / "x_1.mcap");
  EXPECT_EQ(msk::recorder::recording_files(first), files);
  EXPECT_FALSE(std::filesystem::exists(split_file_path(first, files.size())));

  const auto back = recorder_test::read_all(files);
  ASSERT_EQ(back.size(), samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(back[i].sequence, samples[i].sequence) << i;
    EXPECT_EQ(back[i].receive_ns, samples[i].receive_ns) << i;
    EXPECT_EQ(back[i].cdr, samples[i].cdr) << i;
  }
}

TEST(recorder_split, ByReceiveTime) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto first = dir / "t.mcap";
  std::vector<std::filesystem::path> files;
  {
    BagWriter bag({.path = first, .split_duration = std::chrono::seconds(1)});
    const uint32_t a = bag.add_stream(recorder_test::stream("motion/markers", "msk::MarkerFrame", 1));
    const uint32_t b = bag.add_stream(recorder_test::stream("model/info", "msk::ModelInfo", 2));
    // 35 samples 100 ms apart from t = 10 s: 3.4 s of receive time; the second stream only
    // in the first second.
    for (uint32_t i = 0; i < 35; ++i) {
      const int64_t t = 10'000'000'000 + i * 100'000'000ll;
      bag.write(recorder_test::sample(i < 10 && i % 2 == 1 ? b : a, t, i + 1));
    }
    files = bag.files();
  }
  ASSERT_EQ(files.size(), 4u);
  EXPECT_EQ(msk::recorder::recording_files(first), files);
  const uint64_t expected_counts[] = {10, 10, 10, 5};
  for (size_t k = 0; k < files.size(); ++k) {
    SCOPED_TRACE(files[k].string());
    expect_stands_alone(files[k]);
    const mcap::Reader reader(files[k]);
    const auto& st = *reader.summary().statistics;
    EXPECT_EQ(st.message_count, expected_counts[k]);
    EXPECT_EQ(st.message_start_time, 10'000'000'000u + k * 1'000'000'000u);
    EXPECT_LT(st.message_end_time - st.message_start_time, 1'000'000'000u);
    EXPECT_EQ(reader.summary().channels.size(), k == 0 ? 2u : 1u);
  }
}

TEST(recorder_split, ByHand) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto first = dir / "h.mcap";
  BagWriter bag({.path = first});
  const uint32_t a = bag.add_stream(recorder_test::stream("motion/markers", "msk::MarkerFrame", 1));
  bag.write(recorder_test::sample(a, 1000, 1));
  bag.split();
  bag.write(recorder_test::sample(a, 2000, 2));
  EXPECT_TRUE(bag.is_open());
  bag.close();
  ASSERT_EQ(bag.files().size(), 2u);
  EXPECT_EQ(bag.files()[1], dir / "h_1.mcap");
  EXPECT_EQ(bag.bytes_written(),
            std::filesystem::file_size(bag.files()[0]) + std::filesystem::file_size(bag.files()[1]));
  for (const auto& f : bag.files()) expect_stands_alone(f);
  const auto back = recorder_test::read_all(bag.files());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].stream_id, back[1].stream_id);
}

TEST(recorder_split, RecordingFilesStopsAtTheFirstGap) {
  msk::test_data::TempDir dir("msk-recorder-");
  for (const char* name : {"r.mcap", "r_1.mcap", "r_2.mcap", "r_4.mcap", "other_1.mcap"})
    recorder_test::write_bytes(dir / name, {'x'}, 1);
  const std::vector<std::filesystem::path> want{dir / "r.mcap", dir / "r_1.mcap", dir / "r_2.mcap"};
  EXPECT_EQ(msk::recorder::recording_files(dir / "r.mcap"), want);
  EXPECT_EQ(msk::recorder::recording_files(dir / "alone.mcap"), std::vector<std::filesystem::path>{dir / "alone.mcap"});
}

}  // namespace
