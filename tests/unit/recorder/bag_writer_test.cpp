// BagWriter: samples of three streams come back from read_recording in order, byte for
// byte, with their times and sequence numbers; the file's summary has one "omgidl" schema
// per type (the self-contained IDL) and one "cdr" channel per stream with its metadata;
// types outside the wire contract and writes after close are refused.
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
using msk::recorder::RecordedSample;
using msk::recorder::RecorderError;
using msk::recorder::StreamInfo;

std::string text_of(const std::vector<std::byte>& b) { return {reinterpret_cast<const char*>(b.data()), b.size()}; }

/// Three streams: markers (MarkerFrame), meshes from two writers of one type (MeshPart).
std::vector<StreamInfo> three_streams() {
  StreamInfo markers = recorder_test::stream("motion/markers", "msk::MarkerFrame", 1);
  markers.dds_sequence = true;
  StreamInfo meshes_a = recorder_test::stream("model/meshes", "msk::MeshPart", 2);
  meshes_a.qos = {
      .reliability = bus::Reliability::reliable, .durability = bus::Durability::transient_local, .history_depth = 0};
  StreamInfo meshes_b = recorder_test::stream("model/meshes", "msk::MeshPart", 3);
  meshes_b.qos = {
      .reliability = bus::Reliability::best_effort, .durability = bus::Durability::volatile_, .history_depth = -1};
  return {markers, meshes_a, meshes_b};
}

/// 60 samples over the three streams, payload sizes 0..~900 bytes, mostly rising times.
std::vector<RecordedSample> samples_of(size_t n, size_t streams) {
  std::vector<RecordedSample> out;
  for (size_t i = 0; i < n; ++i) {
    const auto id = static_cast<uint32_t>((i * 7) % streams);
    int64_t t = 1'700'000'000'000'000'000 + static_cast<int64_t>(i) * 1'000'000;
    if (i % 11 == 5) t -= 1'500'000;  // a late arrival from another writer
    RecordedSample s = recorder_test::sample(id, t, static_cast<uint32_t>(100 + i * 3), (i * 37) % 901);
    s.source_ns = t - static_cast<int64_t>(i % 5) * 1000 - 17;
    out.push_back(std::move(s));
  }
  return out;
}

TEST(recorder_bag_writer, SamplesComeBackInOrderByteForByte) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto path = dir / "rec.mcap";
  const auto streams = three_streams();
  const auto samples = samples_of(60, streams.size());
  {
    BagWriter bag({.path = path, .chunk_size = 4096});
    for (uint32_t i = 0; i < streams.size(); ++i) ASSERT_EQ(bag.add_stream(streams[i]), i);
    EXPECT_EQ(bag.streams(), 3u);
    EXPECT_EQ(bag.stream(1).writer, streams[1].writer);
    EXPECT_THROW((void)bag.stream(3), RecorderError);
    for (const auto& s : samples) bag.write(s);
    EXPECT_EQ(bag.messages(), samples.size());
    bag.close();
    EXPECT_FALSE(bag.is_open());
    EXPECT_EQ(bag.files(), std::vector<std::filesystem::path>{path});
    EXPECT_EQ(bag.bytes_written(), std::filesystem::file_size(path));
  }
  msk::recorder::RecordingIndex index;
  std::vector<std::string> notes;
  const auto back = recorder_test::read_all({path}, &index, &notes);
  EXPECT_TRUE(notes.empty());
  ASSERT_EQ(back.size(), samples.size());
  ASSERT_EQ(index.streams.size(), 3u);
  EXPECT_GT(index.chunks, 1u);
  for (size_t i = 0; i < samples.size(); ++i) {
    SCOPED_TRACE("sample " + std::to_string(i));
    const StreamInfo& s = index.streams[back[i].stream_id];
    const StreamInfo& want = streams[samples[i].stream];
    EXPECT_EQ(s.topic, want.topic);
    EXPECT_EQ(s.type_name, want.type_name);
    EXPECT_EQ(s.writer, want.writer);
    EXPECT_EQ(s.qos.reliability, want.qos.reliability);
    EXPECT_EQ(s.qos.durability, want.qos.durability);
    EXPECT_EQ(s.qos.history_depth, want.qos.history_depth);
    EXPECT_EQ(s.dds_sequence, want.dds_sequence);
    EXPECT_EQ(back[i].receive_ns, samples[i].receive_ns);
    EXPECT_EQ(back[i].source_ns, samples[i].source_ns);
    EXPECT_EQ(back[i].sequence, samples[i].sequence);
    EXPECT_EQ(back[i].cdr, samples[i].cdr);
  }
}

TEST(recorder_bag_writer, SummaryHasSchemasAndChannels) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto path = dir / "rec.mcap";
  const auto streams = three_streams();
  {
    BagWriter bag({.path = path});
    for (const auto& s : streams) bag.add_stream(s);
    for (const auto& s : samples_of(9, streams.size())) bag.write(s);
  }  // closed by the destructor
  const mcap::Reader reader(path);
  const mcap::Summary& sum = reader.summary();
  // One schema per type, named by it, with the self-contained IDL.
  ASSERT_EQ(sum.schemas.size(), 2u);
  for (const auto& [id, schema] : sum.schemas) {
    SCOPED_TRACE(schema.name);
    EXPECT_EQ(schema.id, id);
    EXPECT_EQ(schema.encoding, "omgidl");
    const bus::TypeSupport* t = bus::find_type_support(schema.name);
    ASSERT_NE(t, nullptr);
    EXPECT_EQ(text_of(schema.data), msk::recorder::self_contained_idl(*t));
  }
  // One channel per stream, of its type's schema, with its metadata.
  ASSERT_EQ(sum.channels.size(), 3u);
  std::vector<bool> seen(streams.size(), false);
  for (const auto& [id, c] : sum.channels) {
    EXPECT_EQ(c.message_encoding, "cdr");
    ASSERT_EQ(sum.schemas.count(c.schema_id), 1u);
    size_t k = 0;
    while (k < streams.size() && c.metadata != msk::recorder::channel_metadata(streams[k])) ++k;
    ASSERT_LT(k, streams.size()) << "channel " << id << " matches no stream";
    EXPECT_FALSE(seen[k]);
    seen[k] = true;
    EXPECT_EQ(c.topic, streams[k].topic);
    EXPECT_EQ(sum.schemas.at(c.schema_id).name, streams[k].type_name);
  }
  ASSERT_TRUE(sum.statistics.has_value());
  EXPECT_EQ(sum.statistics->message_count, 9u);
  EXPECT_EQ(sum.statistics->channel_count, 3u);
  EXPECT_EQ(sum.statistics->schema_count, 2u);
}

TEST(recorder_bag_writer, OnlyUsedStreamsGetChannels) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto path = dir / "rec.mcap";
  {
    BagWriter bag({.path = path});
    const auto streams = three_streams();
    for (const auto& s : streams) bag.add_stream(s);
    bag.write(recorder_test::sample(2, 1000, 1));
    bag.write(recorder_test::sample(2, 2000, 2));
  }
  const mcap::Reader reader(path);
  ASSERT_EQ(reader.summary().channels.size(), 1u);
  EXPECT_EQ(reader.summary().channels.begin()->second.metadata.at("dds.writer"), recorder_test::guid(3).to_string());
  EXPECT_EQ(reader.summary().schemas.size(), 1u);
}

TEST(recorder_bag_writer, TypeOutsideTheContractIsRefused) {
  msk::test_data::TempDir dir("msk-recorder-");
  BagWriter bag({.path = dir / "rec.mcap"});
  std::string what;
  try {
    bag.add_stream(recorder_test::stream("custom/topic", "msk::NotAWireType"));
  } catch (const RecorderError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("custom/topic"), std::string::npos) << what;
  EXPECT_NE(what.find("msk::NotAWireType"), std::string::npos) << what;
  EXPECT_EQ(bag.streams(), 0u);
  EXPECT_THROW(bag.add_stream(recorder_test::stream("t", "MarkerFrame")), RecorderError);  // not scoped
  // A refused stream takes no id: the next one is 0.
  EXPECT_EQ(bag.add_stream(recorder_test::stream("motion/markers", "msk::MarkerFrame")), 0u);
}

TEST(recorder_bag_writer, UnknownStreamAndWritesAfterCloseThrow) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto path = dir / "rec.mcap";
  BagWriter bag({.path = path});
  const uint32_t id = bag.add_stream(recorder_test::stream("motion/markers", "msk::MarkerFrame"));
  EXPECT_THROW(bag.write(recorder_test::sample(id + 1, 1000, 1)), RecorderError);
  bag.write(recorder_test::sample(id, 1000, 1));
  bag.close();
  bag.close();  // idempotent
  EXPECT_FALSE(bag.is_open());
  EXPECT_THROW(bag.write(recorder_test::sample(id, 2000, 2)), RecorderError);
  EXPECT_THROW(bag.split(), RecorderError);
  EXPECT_NO_THROW(bag.flush());
  EXPECT_EQ(bag.messages(), 1u);
  EXPECT_EQ(recorder_test::read_all({path}).size(), 1u);
}

TEST(recorder_bag_writer, FlushPutsTheOpenChunkOnDisk) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto path = dir / "rec.mcap";
  BagWriter bag({.path = path, .compression = mcap::Compression::none});
  const uint32_t id = bag.add_stream(recorder_test::stream("motion/markers", "msk::MarkerFrame"));
  for (uint32_t i = 0; i < 5; ++i) bag.write(recorder_test::sample(id, 1000 + i, i, 500));
  const uint64_t before = bag.bytes_written();
  bag.flush();
  EXPECT_GT(bag.bytes_written(), before + 5 * 500);
  // The unclosed file already holds the five messages, read by a scan.
  EXPECT_EQ(mcap::scan(path).messages, 5u);
}

// write_owned keeps large samples' buffers (uncompressed) and copies the rest: the files,
// split ones included, are those write() makes, and every kept buffer comes back once with
// its stream, the last ones when the recording closes.
TEST(recorder_bag_writer, OwnedSamplesMakeTheSameFilesAndTheirBuffersComeBack) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto streams = three_streams();
  std::vector<RecordedSample> samples;
  for (size_t i = 0; i < 40; ++i) {
    const size_t n = i % 4 == 0 ? 500 : 70'000 + i * 1000;  // kept from 64 KB on
    samples.push_back(recorder_test::sample(static_cast<uint32_t>(i % 3), 1'000'000'000 + static_cast<int64_t>(i),
                                            static_cast<uint32_t>(i + 1), n));
  }
  const auto record = [&](const std::filesystem::path& path, bool owned, std::vector<mcap::Payload>* back) {
    BagWriter bag(
        {.path = path, .compression = mcap::Compression::none, .chunk_size = 300'000, .split_bytes = 1u << 20});
    for (const auto& s : streams) bag.add_stream(s);
    for (RecordedSample s : samples) {
      if (!owned) {
        bag.write(s);
        continue;
      }
      const bool copied = s.cdr.size() < 64 * 1024;
      bag.write_owned(s);
      EXPECT_EQ(s.cdr.empty(), !copied);
      bag.take_released(*back);
    }
    bag.close();
    if (back != nullptr) bag.take_released(*back);
    return bag.files();
  };
  std::vector<mcap::Payload> back;
  const auto copied = record(dir / "copied.mcap", false, nullptr);
  const auto owned = record(dir / "owned.mcap", true, &back);
  ASSERT_EQ(copied.size(), owned.size());
  EXPECT_GT(owned.size(), 1u);
  for (size_t f = 0; f < owned.size(); ++f)
    EXPECT_TRUE(recorder_test::read_bytes(owned[f]) == recorder_test::read_bytes(copied[f])) << owned[f];
  EXPECT_EQ(back.size(), 30u);
  for (const mcap::Payload& p : back) {
    const auto same =
        std::find_if(samples.begin(), samples.end(), [&](const RecordedSample& s) { return s.cdr == p.bytes; });
    ASSERT_NE(same, samples.end());
    EXPECT_EQ(same->stream, p.tag);
  }
}

}  // namespace
