// read_recording: a stream that appears in several split files gets one id; returning false
// from the callback stops the reading; a file without a summary (cut in the middle of its
// last chunk) is read by a scan, with a note, delivering exactly its complete chunks.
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

/// A recording of `n` samples of three streams (two share a topic and type, with different
/// writers), split by hand every `per_file` samples; returns the samples written.
std::vector<RecordedSample> write_split(const std::filesystem::path& first, size_t n, size_t per_file,
                                        std::vector<std::filesystem::path>& files, uint64_t chunk_size = 4u << 20) {
  BagWriter bag({.path = first, .compression = mcap::Compression::none, .chunk_size = chunk_size});
  bag.add_stream(recorder_test::stream("motion/markers", "msk::MarkerFrame", 1));
  bag.add_stream(recorder_test::stream("model/meshes", "msk::MeshPart", 2));
  bag.add_stream(recorder_test::stream("model/meshes", "msk::MeshPart", 3));
  std::vector<RecordedSample> out;
  for (size_t i = 0; i < n; ++i) {
    if (i > 0 && i % per_file == 0) bag.split();
    // The third stream only in the first file; the others in every file.
    const auto id = static_cast<uint32_t>(i < per_file ? i % 3 : i % 2);
    out.push_back(recorder_test::sample(id, 5'000'000'000 + static_cast<int64_t>(i) * 2'000'000,
                                        static_cast<uint32_t>(i + 1), 40 + i % 50));
    bag.write(out.back());
  }
  bag.close();
  files = bag.files();
  return out;
}

TEST(recorder_read, StreamsMergeAcrossSplitFiles) {
  msk::test_data::TempDir dir("msk-recorder-");
  std::vector<std::filesystem::path> files;
  const auto samples = write_split(dir / "m.mcap", 40, 10, files);
  ASSERT_EQ(files.size(), 4u);
  msk::recorder::RecordingIndex index;
  std::vector<std::string> notes;
  const auto back = recorder_test::read_all(files, &index, &notes);
  EXPECT_TRUE(notes.empty());
  ASSERT_EQ(back.size(), samples.size());
  // Three streams over four files: the two meshes writers are told apart, each stream once.
  ASSERT_EQ(index.streams.size(), 3u);
  EXPECT_EQ(index.chunks, 4u);
  std::vector<uint32_t> id_of_written(3, UINT32_MAX);
  for (size_t i = 0; i < samples.size(); ++i) {
    SCOPED_TRACE("sample " + std::to_string(i));
    uint32_t& id = id_of_written[samples[i].stream];
    if (id == UINT32_MAX) id = back[i].stream_id;
    EXPECT_EQ(back[i].stream_id, id);
    EXPECT_EQ(back[i].sequence, samples[i].sequence);
    EXPECT_EQ(back[i].cdr, samples[i].cdr);
  }
  EXPECT_EQ(index.streams[id_of_written[1]].writer, recorder_test::guid(2));
  EXPECT_EQ(index.streams[id_of_written[2]].writer, recorder_test::guid(3));
  EXPECT_EQ(index.streams[id_of_written[0]].topic, "motion/markers");
}

TEST(recorder_read, FalseFromTheCallbackStops) {
  msk::test_data::TempDir dir("msk-recorder-");
  std::vector<std::filesystem::path> files;
  const auto samples = write_split(dir / "s.mcap", 30, 10, files);
  for (size_t stop_at : {size_t{1}, size_t{4}, size_t{10}, size_t{15}, size_t{30}}) {
    SCOPED_TRACE("stop at " + std::to_string(stop_at));
    size_t calls = 0;
    const auto index = msk::recorder::read_recording(files, [&](const msk::recorder::PlaybackSample& s) {
      EXPECT_EQ(s.message->sequence, samples[calls].sequence);
      return ++calls < stop_at;
    });
    EXPECT_EQ(calls, stop_at);
    EXPECT_GE(index.streams.size(), 1u);
  }
}

/// Messages of `samples` in the complete chunks of `file` before byte `cut`, by their
/// (unique, rising) receive times.
size_t messages_before(const std::filesystem::path& file, uint64_t cut, const std::vector<RecordedSample>& samples,
                       uint64_t* complete = nullptr) {
  const mcap::Reader reader(file);
  uint64_t end_time = 0, chunks = 0;
  for (const auto& c : reader.summary().chunk_indexes) {
    if (c.chunk_start_offset + c.chunk_length <= cut) {
      end_time = std::max(end_time, c.message_end_time);
      ++chunks;
    }
  }
  if (complete) *complete = chunks;
  return static_cast<size_t>(std::count_if(samples.begin(), samples.end(), [&](const RecordedSample& s) {
    return chunks > 0 && static_cast<uint64_t>(s.receive_ns) <= end_time;
  }));
}

/// Cuts a copy of `file` at the middle of its last chunk; returns the offset of the cut.
uint64_t cut_in_last_chunk(const std::filesystem::path& file, const std::filesystem::path& copy) {
  const mcap::Reader reader(file);
  const auto& chunks = reader.summary().chunk_indexes;
  const auto last = std::max_element(chunks.begin(), chunks.end(), [](const auto& a, const auto& b) {
    return a.chunk_start_offset < b.chunk_start_offset;
  });
  const uint64_t cut = last->chunk_start_offset + last->chunk_length / 2;
  recorder_test::write_bytes(copy, recorder_test::read_bytes(file), cut);
  return cut;
}

TEST(recorder_read, FileWithoutSummaryIsScanned) {
  msk::test_data::TempDir dir("msk-recorder-");
  std::vector<std::filesystem::path> files;
  const auto samples = write_split(dir / "c.mcap", 50, 1000, files, 1024);  // one file, many chunks
  ASSERT_EQ(files.size(), 1u);
  const auto cut_file = dir / "cut.mcap";
  const uint64_t cut = cut_in_last_chunk(files[0], cut_file);
  uint64_t complete = 0;
  const size_t expected = messages_before(files[0], cut, samples, &complete);
  ASSERT_GT(complete, 2u);
  ASSERT_GT(expected, 0u);
  ASSERT_LT(expected, samples.size());
  EXPECT_THROW(mcap::Reader{cut_file}, mcap::FormatError);

  msk::recorder::RecordingIndex index;
  std::vector<std::string> notes;
  const auto back = recorder_test::read_all({cut_file}, &index, &notes);
  ASSERT_EQ(back.size(), expected);
  for (size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].sequence, samples[i].sequence) << i;
    EXPECT_EQ(back[i].receive_ns, samples[i].receive_ns) << i;
    EXPECT_EQ(back[i].source_ns, samples[i].source_ns) << i;
    EXPECT_EQ(back[i].cdr, samples[i].cdr) << i;
  }
  EXPECT_EQ(index.chunks, complete);
  EXPECT_EQ(index.streams.size(), 3u);  // types from the channels' dds.type
  for (const auto& s : index.streams) EXPECT_FALSE(s.type_name.empty());
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find(cut_file.string()), std::string::npos) << notes[0];
  EXPECT_NE(notes[0].find("no summary"), std::string::npos) << notes[0];

  // Stopping works in a scanned file too.
  size_t calls = 0;
  msk::recorder::read_recording({cut_file, files[0]},
                                [&](const msk::recorder::PlaybackSample&) { return ++calls < 2; });
  EXPECT_EQ(calls, 2u);
}

TEST(recorder_read, CutLastFileOfASplitRecording) {
  msk::test_data::TempDir dir("msk-recorder-");
  std::vector<std::filesystem::path> files;
  const auto samples = write_split(dir / "p.mcap", 60, 20, files, 512);
  ASSERT_EQ(files.size(), 3u);
  const uint64_t cut = cut_in_last_chunk(files[2], dir / "cut.mcap");
  const std::vector<RecordedSample> last(samples.begin() + 40, samples.end());
  const size_t in_last = messages_before(files[2], cut, last);
  ASSERT_GT(in_last, 0u);
  ASSERT_LT(in_last, last.size());
  std::filesystem::rename(dir / "cut.mcap", files[2]);

  msk::recorder::RecordingIndex index;
  std::vector<std::string> notes;
  const auto back = recorder_test::read_all(files, &index, &notes);
  ASSERT_EQ(back.size(), 40 + in_last);
  for (size_t i = 0; i < back.size(); ++i) EXPECT_EQ(back[i].sequence, samples[i].sequence) << i;
  // The scanned file's streams are the same streams as the indexed files' ones.
  EXPECT_EQ(index.streams.size(), 3u);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find(files[2].string()), std::string::npos) << notes[0];
}

}  // namespace
