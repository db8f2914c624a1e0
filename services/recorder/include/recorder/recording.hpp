#pragma once
/// \file Reading recordings back: the streams and samples of one or more MCAP files (the
/// files of a split recording, in order), and the summary `msk-bag info` prints.
#include <recorder/stream.hpp>

#include <mcap/records.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace msk::recorder {

/// One recorded message with the stream it belongs to.
struct PlaybackSample {
  const StreamInfo* stream = nullptr;
  uint32_t stream_id = 0;  ///< the stream's index in RecordingIndex::streams
  const mcap::Message* message = nullptr;
};

/// The streams of a recording, merged over its files: a stream (same topic, type and
/// writer) that appears in several files gets one id.
struct RecordingIndex {
  std::vector<StreamInfo> streams;
  uint64_t chunks = 0;  ///< complete chunks read
};

/// Calls `on_sample` for every message of `files` in file order (a file without a summary,
/// e.g. one a crash left, is read by a linear scan up to its last complete chunk; a note
/// saying so goes to `on_note`). Returning false from `on_sample` stops the reading.
/// \throws mcap::IoError; mcap::FormatError for a corrupt chunk of an indexed file;
/// RecorderError for channel metadata that does not parse.
RecordingIndex read_recording(const std::vector<std::filesystem::path>& files,
                              const std::function<bool(const PlaybackSample&)>& on_sample,
                              const std::function<void(const std::string&)>& on_note = {});

/// The streams and time span of a recording, from the summaries of its files (a file without
/// one is scanned).
struct RecordingExtent {
  std::vector<StreamInfo> streams;   ///< each (topic, type, writer) once, in order of appearance
  int64_t start_ns = 0, end_ns = 0;  ///< first and last receive time (0, 0 when empty)
  uint64_t messages = 0;
};

/// \throws as read_recording.
RecordingExtent describe_recording(const std::vector<std::filesystem::path>& files);

/// What `msk-bag info` prints for one topic.
struct TopicSummary {
  std::string topic;
  std::string type_name;
  size_t writers = 0;
  uint64_t messages = 0;
  uint64_t bytes = 0;
  int64_t first_ns = 0, last_ns = 0;  ///< receive times
  std::string reliability, durability;
  /// Messages per second over the topic's own span (0 with fewer than two messages).
  double rate_hz() const;
};

/// What `msk-bag info` prints for a recording.
struct RecordingSummary {
  std::vector<std::filesystem::path> files;
  std::vector<TopicSummary> topics;  ///< by topic name
  uint64_t messages = 0;
  uint64_t bytes = 0;       ///< payload bytes
  uint64_t file_bytes = 0;  ///< on disk
  uint64_t chunks = 0;
  int64_t start_ns = 0, end_ns = 0;
  std::vector<std::string> notes;  ///< e.g. "file X has no summary (read by scan)"
};

/// Summarises a recording by reading every message. \throws as read_recording.
RecordingSummary summarise_recording(const std::vector<std::filesystem::path>& files);

/// The summary as the text `msk-bag info` prints (a table of topics).
std::string format_summary(const RecordingSummary& summary);

/// The files of the recording whose first file is `first`: it and its split files
/// `<stem>_1.mcap`, `<stem>_2.mcap`, ... that exist.
std::vector<std::filesystem::path> recording_files(const std::filesystem::path& first);

}  // namespace msk::recorder
