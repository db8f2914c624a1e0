#pragma once
/// \file Writing MCAP files: header, schemas and channels in the data section, messages in
/// compressed chunks each followed by its message indexes, then the summary (schemas,
/// channels, statistics, chunk indexes, summary offsets) and the footer, with CRCs.
///
/// Crash safety: schema and channel records are written straight to the file (outside
/// chunks) before the first message that uses them, and each chunk is written with one
/// writev(2) call as soon as it is full and compressed, so a process killed at any moment
/// leaves every completed chunk on disk, readable by mcap::scan and mcap::recover.
///
/// Full chunks are compressed on the writer's background threads, side by side, and written
/// in order while the caller fills the next one (at most chunk_threads chunks wait; write()
/// then waits for the oldest). A write error of such a chunk is thrown by the next call
/// (write, flush, close, add_*).
#include <mcap/errors.hpp>
#include <mcap/records.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace mcap {

/// How a Writer lays out its file. Built with designated initialisers.
struct WriterOptions {
  std::string profile;               ///< the header's profile ("" or e.g. "ros2"); we leave it empty
  std::string library = "msk-mcap";  ///< the header's library field
  Compression compression = Compression::zstd;
  int compression_level = 1;       ///< zstd level (1 fast .. 19); lz4: 0 default, >0 HC level
  uint64_t chunk_size = 4u << 20;  ///< a chunk is closed once its uncompressed records reach this (bytes)
  bool fsync_chunks = false;       ///< fdatasync after every chunk (survives power loss, not just a crash)
  bool sync_on_close = true;       ///< fdatasync once when the file is closed (a closed recording is on the disk)
  /// Start the disk writing each chunk's pages as soon as the chunk is written
  /// (sync_file_range, without waiting): the page cache would otherwise hold the whole
  /// recording until the close's sync, which then waits for all of it at the disk's speed.
  bool start_writeback = true;
  bool data_section_crc = true;  ///< compute the Data End record's CRC of the data section
  /// Compress and write each full chunk on a thread of the writer's own while the caller
  /// fills the next (false: in the calling thread, inside write()).
  bool background_chunks = true;
  /// Full chunks compressed at once, each on a thread of its own (written in order): one
  /// core's zstd is slower than a recorder's input on a 2-core machine.
  unsigned chunk_threads = 2;
};

/// A message's data handed to the writer to keep (Writer::write_payload), with a tag of the
/// caller's that comes back with it.
struct Payload {
  std::vector<std::byte> bytes;
  uint32_t tag = 0;
};

/// An MCAP file being written. Valid once constructed; close() (or the destructor) writes
/// the summary and footer. Not thread-safe: one thread writes.
class Writer {
 public:
  /// Creates (truncates) `file` and writes the magic and header.
  /// \throws IoError when the file cannot be created; DiskFullError.
  Writer(const std::filesystem::path& file, WriterOptions options = {});
  ~Writer();  ///< close(), swallowing errors (call close() to see them)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  Writer(Writer&&) noexcept;
  Writer& operator=(Writer&&) noexcept;

  /// Adds a schema; returns its id (1, 2, ...). Written to the file at once.
  /// \throws IoError, DiskFullError; std::logic_error after close().
  uint16_t add_schema(const std::string& name, const std::string& encoding, std::span<const std::byte> data);
  /// Adds a channel of schema `schema_id` (0: none, else an id add_schema returned); returns
  /// its id (0, 1, ...). Written to the file at once.
  /// \throws std::invalid_argument for an unknown schema id; IoError, DiskFullError.
  uint16_t add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});
  /// Appends a message to the open chunk; writes the chunk when it reaches chunk_size.
  /// \throws std::invalid_argument for an unknown channel; IoError, DiskFullError (the file
  /// is then closed, valid up to the last complete chunk; further calls throw std::logic_error).
  void write(const MessageView& message);
  /// As write(), with `payload` as the message's data (message.data is not read). Uncompressed,
  /// the chunk's writev takes the bytes from the payload itself instead of a copy in the
  /// chunk; the payload then comes back through take_released() once its chunk is in the file
  /// (compressed: at once, the bytes copied as by write()).
  void write_payload(const MessageView& message, Payload&& payload);
  /// The payloads of write_payload() done with, moved to `out` (appended). Thread-safe
  /// against the writer's own threads; call from the writing thread.
  void take_released(std::vector<Payload>& out);
  /// Adds a Metadata record (written at once, indexed in the summary).
  void write_metadata(const Metadata& metadata);
  /// Writes the open chunk now (e.g. on a timer, so a crash loses at most that much time).
  void flush();
  /// Writes the open chunk, the Data End record, the summary and the footer; closes the
  /// file. Idempotent. \throws IoError, DiskFullError (the file is then left valid up to the
  /// last complete chunk, with a footer when there was room for one).
  void close();

  bool is_open() const noexcept;
  /// Bytes written to the file so far (chunks flushed; excludes the open chunk).
  uint64_t bytes_written() const noexcept;
  /// Uncompressed bytes in the open chunk.
  uint64_t open_chunk_bytes() const noexcept;
  /// The statistics so far (counts include messages in the open chunk).
  const Statistics& statistics() const noexcept;
  const std::filesystem::path& path() const noexcept;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace mcap
