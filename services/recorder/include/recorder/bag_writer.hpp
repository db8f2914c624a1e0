#pragma once
/// \file Writing recorded streams to MCAP files, split by size or duration.
#include <recorder/scene.hpp>
#include <recorder/stream.hpp>

#include <mcap/writer.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <vector>

namespace msk::recorder {

/// Where and how a recording is written. Built with designated initialisers.
struct BagOptions {
  /// The first file. After a split, file k (k = 1, 2, ...) is `<stem>_<k>.mcap` beside it.
  std::filesystem::path path = "recording.mcap";
  mcap::Compression compression = mcap::Compression::zstd;
  int compression_level = 1;
  uint64_t chunk_size = 4u << 20;              ///< uncompressed bytes per chunk
  uint64_t split_bytes = 0;                    ///< start a new file past this size (0: never)
  std::chrono::nanoseconds split_duration{0};  ///< start a new file past this span of receive time (0: never)
  bool fsync_chunks = false;                   ///< fdatasync every chunk
  /// Also write Foxglove's scene (recorder/scene.hpp) made from the samples, on the scene
  /// channels of every file.
  bool foxglove_scene = false;
};

/// One sample handed to a BagWriter.
struct RecordedSample {
  uint32_t stream = 0;         ///< an id BagWriter::add_stream returned
  int64_t receive_ns = 0;      ///< MCAP log_time
  int64_t source_ns = 0;       ///< MCAP publish_time
  uint32_t sequence = 0;       ///< MCAP sequence
  std::vector<std::byte> cdr;  ///< the serialized sample as received, encapsulation header included
};

/// The files of a recording, written one after another. Each file stands alone: its
/// schemas and channels are written before the first message that needs them.
class BagWriter {
 public:
  /// Opens the first file. \throws mcap::IoError, mcap::DiskFullError.
  explicit BagWriter(BagOptions options);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// Registers a stream; returns its id. \throws RecorderError when its type is not in the
  /// wire contract (no schema to store).
  uint32_t add_stream(const StreamInfo& stream);
  const StreamInfo& stream(uint32_t id) const;
  size_t streams() const noexcept { return streams_.size(); }

  /// Writes a sample, first splitting when the size or duration limit is passed.
  /// \throws mcap::IoError, mcap::DiskFullError (the recording is then closed, valid up to its
  /// last complete chunk); RecorderError after close().
  void write(const RecordedSample& sample);
  /// As write(), but a large sample's bytes may be kept instead of copied (uncompressed
  /// files without the scene: the file takes them from the buffer itself, moved out of
  /// `sample.cdr`); the buffer then comes back through take_released() once on disk, tagged
  /// with the sample's stream. A sample whose `cdr` still has its buffer was copied.
  void write_owned(RecordedSample& sample);
  /// The buffers write_owned() kept and the files are done with, moved to `out` (appended).
  void take_released(std::vector<mcap::Payload>& out);
  /// Closes the current file (summary and footer) and opens the next.
  void split();
  /// Writes the open chunk to disk.
  void flush();
  /// Closes the current file. Idempotent.
  void close();
  bool is_open() const noexcept;

  /// Every file written or being written, in order.
  const std::vector<std::filesystem::path>& files() const noexcept { return files_; }
  uint64_t messages() const noexcept { return messages_; }
  /// Bytes on disk over all files (chunks written so far).
  uint64_t bytes_written() const noexcept;
  /// With foxglove_scene: the scene messages written, and the samples no scene could be made
  /// of (bytes that are not their type), with the first such error naming topic and time.
  uint64_t scene_messages() const noexcept { return scene_messages_; }
  uint64_t scene_failures() const noexcept { return scene_failures_; }
  const std::string& first_scene_error() const noexcept { return scene_error_; }

 private:
  void open_next();
  uint16_t channel_in_file(uint32_t stream);
  uint16_t schema_in_file(const std::string& type_name);
  void write_message(uint16_t channel, const RecordedSample& sample, uint32_t sequence,
                     std::span<const std::byte> data);
  /// Splits when a limit is passed; the sample's channel in the open file.
  uint16_t prepare(const RecordedSample& sample);
  void write_scene(const RecordedSample& sample);

  BagOptions options_;
  std::vector<StreamInfo> streams_;
  std::vector<std::filesystem::path> files_;
  std::unique_ptr<mcap::Writer> file_;
  std::vector<mcap::Payload> released_;             // from files closed since the last take_released()
  std::vector<int32_t> channel_of_stream_;          // in the open file, -1 when not written yet
  std::map<std::string, uint16_t> schema_of_type_;  // in the open file
  uint64_t closed_bytes_ = 0;
  uint64_t messages_ = 0;
  int64_t file_first_ns_ = -1;
  std::unique_ptr<SceneBuilder> scene_;  // with foxglove_scene
  std::vector<int32_t> scene_channel_;   // per scene channel, in the open file
  std::vector<uint32_t> scene_sequence_;
  uint64_t scene_messages_ = 0, scene_failures_ = 0;
  std::string scene_error_;
};

/// The path of file `index` of a recording whose first file is `first` (index 0 is `first`).
std::filesystem::path split_file_path(const std::filesystem::path& first, size_t index);

}  // namespace msk::recorder
