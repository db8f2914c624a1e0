// MCAP round trips: every compression with several channels over many small chunks, read
// back byte-exact through Reader and scan, with statistics, chunk indexes and metadata.
#include <mcap/reader.hpp>
#include <mcap/writer.hpp>

#include <gtest/gtest.h>

#include "mcap_test_support.hpp"
#include "support/temp_dir.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace {

using mcap::Compression;
using mcap_test::Sample;

class mcap_roundtrip : public ::testing::TestWithParam<Compression> {};

TEST_P(mcap_roundtrip, ManyChunksByteExact) {
  msk::test_data::TempDir dir("msk-mcap-");
  const auto file = dir / "rt.mcap";
  const std::vector<Sample> samples = mcap_test::make_samples(1500, 4, 11);
  mcap::Writer w = mcap_test::write_samples(file, {.compression = GetParam(), .chunk_size = 1024}, samples, 4, false);
  const mcap::Statistics live = w.statistics();
  EXPECT_EQ(live.message_count, samples.size());
  w.close();
  EXPECT_FALSE(w.is_open());
  EXPECT_EQ(w.bytes_written(), std::filesystem::file_size(file));
  w.close();  // idempotent

  EXPECT_EQ(mcap_test::read_all(file), samples);
  mcap::ScanReport report;
  EXPECT_EQ(mcap_test::scan_all(file, &report), samples);
  EXPECT_FALSE(report.stopped) << *report.stopped;
  EXPECT_TRUE(report.has_footer);
  EXPECT_EQ(report.valid_end, std::filesystem::file_size(file));
  EXPECT_EQ(report.messages, samples.size());

  const mcap::Reader reader(file);
  const mcap::Summary& summary = reader.summary();
  ASSERT_EQ(summary.schemas.size(), 2u);
  EXPECT_EQ(summary.schemas.at(1).name, "msk::A");
  EXPECT_EQ(summary.schemas.at(2).encoding, "omgidl");
  ASSERT_EQ(summary.channels.size(), 4u);
  EXPECT_EQ(summary.channels.at(3).topic, "/msk/topic3");
  EXPECT_EQ(summary.channels.at(3).schema_id, 2);
  EXPECT_EQ(summary.channels.at(3).message_encoding, "cdr");
  EXPECT_EQ(summary.channels.at(3).metadata.at("index"), "3");
  EXPECT_EQ(report.channels.size(), 4u);
  EXPECT_EQ(report.complete_chunks, summary.chunk_indexes.size());

  ASSERT_TRUE(summary.statistics);
  const mcap::Statistics& st = *summary.statistics;
  EXPECT_EQ(st.message_count, samples.size());
  EXPECT_EQ(st.schema_count, 2);
  EXPECT_EQ(st.channel_count, 4u);
  EXPECT_EQ(st.chunk_count, summary.chunk_indexes.size());
  EXPECT_GT(st.chunk_count, 100u);
  EXPECT_EQ(st.metadata_count, 0u);
  std::map<uint16_t, uint64_t> per_channel;
  uint64_t lo = UINT64_MAX, hi = 0;
  for (const Sample& s : samples) {
    ++per_channel[s.channel_id];
    lo = std::min(lo, s.log_time);
    hi = std::max(hi, s.log_time);
  }
  EXPECT_EQ(st.channel_message_counts, per_channel);
  EXPECT_EQ(st.message_start_time, lo);
  EXPECT_EQ(st.message_end_time, hi);
  EXPECT_EQ(live.channel_message_counts, per_channel);

  // Chunk indexes: in file order, each chunk's time range covering its messages.
  uint64_t previous_end = 0;
  size_t next = 0;
  uint64_t uncompressed = 0;
  for (const mcap::ChunkIndex& c : summary.chunk_indexes) {
    EXPECT_GE(c.chunk_start_offset, previous_end);
    previous_end = c.chunk_start_offset + c.chunk_length + c.message_index_length;
    EXPECT_EQ(c.compression, mcap::compression_name(GetParam()));
    EXPECT_FALSE(c.message_index_offsets.empty());
    for (const auto& [channel, offset] : c.message_index_offsets) {
      EXPECT_GE(offset, c.chunk_start_offset + c.chunk_length);
      EXPECT_LT(offset, previous_end);
    }
    if (GetParam() == Compression::none) {
      EXPECT_EQ(c.compressed_size, c.uncompressed_size);
    }
    uncompressed += c.uncompressed_size;
    EXPECT_LE(c.message_start_time, c.message_end_time);
    if (&c != &summary.chunk_indexes.back()) {
      EXPECT_GE(c.uncompressed_size, 1024u);  // closed at chunk_size
    }
    // The messages of this chunk are the next ones in file order; their times are in range.
    uint64_t messages_in_chunk_bytes = 0;
    uint64_t first = UINT64_MAX, last = 0;
    while (next < samples.size() && messages_in_chunk_bytes < c.uncompressed_size) {
      messages_in_chunk_bytes += 9 + 22 + samples[next].data.size();
      first = std::min(first, samples[next].log_time);
      last = std::max(last, samples[next].log_time);
      ++next;
    }
    EXPECT_EQ(messages_in_chunk_bytes, c.uncompressed_size);
    EXPECT_EQ(c.message_start_time, first);
    EXPECT_EQ(c.message_end_time, last);
  }
  EXPECT_EQ(next, samples.size());
  EXPECT_GT(uncompressed, 0u);
}

// A chunk compressed and written on the writer's thread makes the same file as one written
// inside write(): only the time it is written differs.
TEST_P(mcap_roundtrip, BackgroundChunksMakeTheSameFile) {
  msk::test_data::TempDir dir("msk-mcap-");
  const std::vector<Sample> samples = mcap_test::make_samples(3000, 3, 17, 2000);
  const auto background = dir / "background.mcap", inline_ = dir / "inline.mcap";
  mcap_test::write_samples(background, {.compression = GetParam(), .chunk_size = 4096}, samples, 3);
  mcap_test::write_samples(inline_, {.compression = GetParam(), .chunk_size = 4096, .background_chunks = false},
                           samples, 3);
  EXPECT_EQ(mcap_test::read_all(background), samples);
  EXPECT_GT(mcap::Reader(background).summary().chunk_indexes.size(), 100u);
  EXPECT_TRUE(mcap_test::read_bytes(background) == mcap_test::read_bytes(inline_));
}

// Chunks compressed side by side still go into the file in order, each where it would be.
TEST_P(mcap_roundtrip, ChunksCompressedSideBySideMakeTheSameFile) {
  msk::test_data::TempDir dir("msk-mcap-");
  const std::vector<Sample> samples = mcap_test::make_samples(3000, 3, 17, 2000);
  const auto one = dir / "one.mcap";
  mcap_test::write_samples(one, {.compression = GetParam(), .chunk_size = 4096, .chunk_threads = 1}, samples, 3);
  for (const unsigned threads : {2u, 3u}) {
    const auto many = dir / ("threads" + std::to_string(threads) + ".mcap");
    mcap_test::write_samples(many, {.compression = GetParam(), .chunk_size = 4096, .chunk_threads = threads}, samples,
                             3);
    EXPECT_EQ(mcap_test::read_all(many), samples) << threads;
    EXPECT_TRUE(mcap_test::read_bytes(many) == mcap_test::read_bytes(one)) << threads;
  }
}

// Handing each chunk's pages to the disk early changes when they are written, not what: the
// file is the same with and without, chunk ends in the middle of a page included.
TEST_P(mcap_roundtrip, EarlyWritebackMakesTheSameFile) {
  msk::test_data::TempDir dir("msk-mcap-");
  const std::vector<Sample> samples = mcap_test::make_samples(2000, 3, 17, 3000);
  const auto early = dir / "early.mcap", late = dir / "late.mcap";
  mcap_test::write_samples(early, {.compression = GetParam(), .chunk_size = 10'007}, samples, 3);
  mcap_test::write_samples(late, {.compression = GetParam(), .chunk_size = 10'007, .start_writeback = false}, samples,
                           3);
  EXPECT_EQ(mcap_test::read_all(early), samples);
  EXPECT_GT(mcap::Reader(early).summary().chunk_indexes.size(), 50u);
  EXPECT_TRUE(mcap_test::read_bytes(early) == mcap_test::read_bytes(late));
}

// Payloads handed over (write_payload) are laid into the file from their own buffers when
// uncompressed: the same file as written by copy, CRCs included; each comes back once with
// its tag when its chunk is in the file.
TEST_P(mcap_roundtrip, GatheredPayloadsMakeTheSameFile) {
  msk::test_data::TempDir dir("msk-mcap-");
  std::vector<Sample> samples = mcap_test::make_samples(400, 3, 29, 70'000);
  const auto copied = dir / "copied.mcap", gathered = dir / "gathered.mcap";
  const mcap::WriterOptions options{.compression = GetParam(), .chunk_size = 300'000};
  mcap_test::write_samples(copied, options, samples, 3);
  mcap::Writer w = mcap_test::write_samples(gathered, options, {}, 3, false);
  std::vector<mcap::Payload> back;
  for (size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    // Small payloads copied, large ones handed over, mixed in one chunk.
    if (i % 3 == 0) {
      w.write({s.channel_id, s.sequence, s.log_time, s.publish_time, s.data});
    } else {
      w.write_payload({s.channel_id, s.sequence, s.log_time, s.publish_time, {}},
                      mcap::Payload{.bytes = s.data, .tag = static_cast<uint32_t>(i)});
    }
    w.take_released(back);
  }
  w.close();
  w.take_released(back);
  EXPECT_EQ(mcap_test::read_all(gathered), samples);
  EXPECT_TRUE(mcap_test::read_bytes(gathered) == mcap_test::read_bytes(copied));
  EXPECT_EQ(mcap::scan(gathered, [](const mcap::Channel&, const mcap::Message&) {}).messages, samples.size());
  std::set<uint32_t> tags;
  for (const mcap::Payload& p : back) {
    EXPECT_TRUE(p.bytes == samples[p.tag].data) << p.tag;
    tags.insert(p.tag);
  }
  EXPECT_EQ(back.size(), samples.size() - (samples.size() + 2) / 3);
  EXPECT_EQ(tags.size(), back.size());
}

INSTANTIATE_TEST_SUITE_P(compressions, mcap_roundtrip,
                         ::testing::Values(Compression::none, Compression::lz4, Compression::zstd),
                         [](const auto& info) { return mcap_test::name_of(info.param); });

TEST(mcap_roundtrip, LevelsAndLargeMessages) {
  msk::test_data::TempDir dir("msk-mcap-");
  for (const auto& [c, level] : std::vector<std::pair<Compression, int>>{
           {Compression::lz4, 0}, {Compression::lz4, 9}, {Compression::zstd, 1}, {Compression::zstd, 19}}) {
    const auto file = dir / "levels.mcap";
    const auto samples = mcap_test::make_samples(20, 2, 5, 300'000);
    mcap_test::write_samples(file, {.compression = c, .compression_level = level, .chunk_size = 100'000}, samples, 2);
    EXPECT_EQ(mcap_test::read_all(file), samples) << mcap::compression_name(c) << " " << level;
  }
}

TEST(mcap_roundtrip, FsyncProfileAndNoDataCrc) {
  msk::test_data::TempDir dir("msk-mcap-");
  const auto file = dir / "opts.mcap";
  const auto samples = mcap_test::make_samples(200, 2, 8);
  mcap_test::write_samples(file,
                           {.profile = "x-msk",
                            .library = "test",
                            .compression = Compression::lz4,
                            .chunk_size = 2048,
                            .fsync_chunks = true,
                            .data_section_crc = false},
                           samples, 2);
  EXPECT_EQ(mcap_test::read_all(file), samples);
  EXPECT_EQ(mcap_test::scan_all(file), samples);
}

TEST(mcap_roundtrip, MetadataReadBackThroughSummary) {
  msk::test_data::TempDir dir("msk-mcap-");
  const auto file = dir / "meta.mcap";
  {
    mcap::Writer w(file, {.compression = Compression::zstd, .chunk_size = 256});
    w.write_metadata({"session", {{"patient", "P001"}, {"task", "gait"}}});
    const uint16_t ch = w.add_channel(0, "/raw", "json");
    const std::string payload = "{\"x\":1}";
    for (uint32_t i = 0; i < 40; ++i) w.write({ch, i, 1000 + i, 1000 + i, std::as_bytes(std::span(payload))});
    w.write_metadata({"calibration", {}});
    EXPECT_EQ(w.statistics().metadata_count, 2u);
  }  // the destructor closes
  const mcap::Reader reader(file);
  const auto& metadata = reader.summary().metadata;
  ASSERT_EQ(metadata.size(), 2u);
  EXPECT_EQ(metadata[0].name, "session");
  EXPECT_EQ(metadata[0].values.at("patient"), "P001");
  EXPECT_EQ(metadata[0].values.at("task"), "gait");
  EXPECT_EQ(metadata[1].name, "calibration");
  EXPECT_TRUE(metadata[1].values.empty());
  EXPECT_EQ(reader.summary().statistics->metadata_count, 2u);
  EXPECT_EQ(reader.summary().channels.at(0).schema_id, 0);
  EXPECT_EQ(mcap::scan(file).metadata.size(), 2u);
  size_t n = 0;
  reader.for_each_message([&](const mcap::Channel& c, const mcap::Message&) {
    EXPECT_EQ(c.topic, "/raw");
    ++n;
  });
  EXPECT_EQ(n, 40u);
}

TEST(mcap_roundtrip, EmptyFileAndFlush) {
  msk::test_data::TempDir dir("msk-mcap-");
  const auto file = dir / "empty.mcap";
  mcap::Writer(file, {}).close();
  const mcap::Reader empty(file);
  EXPECT_EQ(empty.summary().statistics->message_count, 0u);
  EXPECT_TRUE(empty.summary().chunk_indexes.empty());
  EXPECT_TRUE(mcap::scan(file).has_footer);

  mcap::Writer w(dir / "flush.mcap", {.chunk_size = 1 << 20});
  const uint16_t ch = w.add_channel(0, "/t", "raw");
  const std::byte b[3] = {std::byte{1}, std::byte{2}, std::byte{3}};
  w.write({ch, 1, 5, 5, b});
  EXPECT_GT(w.open_chunk_bytes(), 0u);
  const uint64_t before = w.bytes_written();
  w.flush();
  EXPECT_EQ(w.open_chunk_bytes(), 0u);
  EXPECT_GT(w.bytes_written(), before);
  w.flush();  // nothing open: no empty chunk
  w.write({ch, 2, 6, 6, b});
  w.close();
  EXPECT_EQ(mcap::Reader(dir / "flush.mcap").summary().chunk_indexes.size(), 2u);
}

TEST(mcap_roundtrip, WriterRefusesBadIdsAndUseAfterClose) {
  msk::test_data::TempDir dir("msk-mcap-");
  mcap::Writer w(dir / "bad.mcap", {});
  EXPECT_THROW(w.add_channel(1, "/t", "cdr"), std::invalid_argument);
  EXPECT_THROW(w.write({0, 0, 0, 0, {}}), std::invalid_argument);
  mcap::Writer moved = std::move(w);
  EXPECT_FALSE(w.is_open());  // NOLINT(bugprone-use-after-move): moved-from is closed
  EXPECT_TRUE(moved.is_open());
  moved.close();
  EXPECT_THROW(moved.add_channel(0, "/t", "cdr"), std::logic_error);
  EXPECT_THROW(moved.flush(), std::logic_error);
  EXPECT_THROW(mcap::Writer(dir / "missing" / "x.mcap", {}), mcap::IoError);
  EXPECT_THROW(mcap::Reader(dir / "nothing.mcap"), mcap::IoError);
  EXPECT_THROW(mcap::scan(dir / "nothing.mcap"), mcap::IoError);
  EXPECT_EQ(mcap::compression_from_name("zstd"), Compression::zstd);
  EXPECT_EQ(mcap::compression_from_name(""), Compression::none);
  EXPECT_THROW(mcap::compression_from_name("bz2"), mcap::FormatError);
}

}  // namespace
