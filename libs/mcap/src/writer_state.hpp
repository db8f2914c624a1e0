#pragma once
// The Writer's state: what is in the file (committed), the open chunk the caller fills, and
// the full chunk the background thread compresses and writes meanwhile.
#include "codec.hpp"
#include "file.hpp"
#include "record_codec.hpp"

#include <mcap/writer.hpp>

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace mcap {

/// A chunk's uncompressed records and per-channel message indexes. The open chunk and the
/// ones being written swap, so each keeps the others' grown buffers.
struct PendingChunk {
  /// The records, but for the data of gathered payloads, which goes between them.
  detail::Builder records;
  /// Payloads whose bytes go into the records at `at` (an offset in `records`), in order.
  std::vector<std::pair<uint64_t, Payload>> gathered;
  uint64_t gathered_bytes = 0;
  std::map<uint16_t, detail::MessageIndexEntries> messages;
  uint64_t start_time = 0;
  uint64_t end_time = 0;
  Statistics stats;  ///< the file's statistics once this chunk is in it

  /// The records' size, gathered data included.
  uint64_t size() const noexcept { return records.size() + gathered_bytes; }
  /// The records in file order: pieces of `records` and the gathered payloads between them.
  void pieces(std::vector<detail::ByteSpan>& out) const;
  void clear();
};

/// A full chunk on its way to the file, with the thread that compresses it. Chunks are
/// compressed side by side, one per slot, and written in the order they were handed off.
struct ChunkSlot {
  PendingChunk chunk;
  std::unique_ptr<detail::Compressor> compressor;
  detail::Builder head, tail;            ///< around the chunk's records; kept so their pages are reused
  detail::ByteSpan body;                 ///< the compressed records (empty when uncompressed: `pieces` are the records)
  std::vector<detail::ByteSpan> pieces;  ///< for the writev: head, the records or body, message indexes
  uint32_t records_crc = 0;
  uint32_t body_crc = 0;  ///< of `body` (with options.data_section_crc)
  uint64_t seq = 0;       ///< its place among the chunks handed off
  bool busy = false;      ///< holds a chunk not yet in the file (State::mutex)
  std::thread thread;
};

struct Writer::State {
  State() = default;
  ~State();  ///< ends the background thread (close() has written what it held)
  State(const State&) = delete;
  State& operator=(const State&) = delete;

  std::filesystem::path path;
  WriterOptions options;
  detail::Fd fd;
  bool open = false;
  /// End of the last complete record in the file. Atomic: bytes_written() reads it while
  /// the background thread writes; everything else reads it only with that thread idle.
  std::atomic<uint64_t> offset{0};
  uint32_t data_crc = 0;        ///< crc32 of the bytes [0, offset) (when options.data_section_crc)
  uint64_t writeback_from = 0;  ///< where the pages not yet handed to the disk begin (start_writeback)

  // In the file.
  std::vector<Schema> schemas;    ///< id i + 1 at index i
  std::vector<Channel> channels;  ///< id i at index i
  std::vector<detail::MetadataIndex> metadata_indexes;
  std::vector<ChunkIndex> chunk_indexes;
  Statistics committed;  ///< the statistics of what the file holds
  Statistics live;       ///< committed plus the open and the pending chunk

  PendingChunk chunk;  ///< the open chunk (the caller's)
  // ---- the chunks being compressed and written (each its slot thread's while busy) ----
  std::vector<ChunkSlot> slots;            ///< options.chunk_threads of them
  std::atomic<uint64_t> pending_bytes{0};  ///< their uncompressed size, until they are in the file
  uint64_t next_seq = 0;                   ///< the caller's: the place of the next chunk handed off
  std::mutex mutex;                        // the slots' busy, written_seq, quit, the failure below
  std::condition_variable changed;
  uint64_t written_seq = 0;  ///< chunks [0, written_seq) are in the file (or dropped after a failure)
  bool quit = false;
  std::vector<Payload> released;    ///< gathered payloads whose chunks are done with (mutex)
  std::atomic<bool> failed{false};  ///< a chunk could not be written (checked without the lock)
  int failed_errno = 0;
  std::string failed_what;

  /// Writes the magic and the header. \throws IoError, DiskFullError.
  void start();
  /// Writes `bytes` (complete records of the data section) with one write, once the pending
  /// chunk is in the file; on failure finishes the file as well as it can and throws (fail()).
  void append(const detail::Bytes& bytes, const std::string& what);
  /// Writes `bytes` without updating data_crc (the caller does).
  void write_out(const detail::Bytes& bytes, const std::string& what);
  /// Appends `m` to the open chunk, its data taken from `payload` (kept until the chunk is
  /// written) when given; hands the chunk off when it reaches chunk_size.
  void add_message(const MessageView& m, Payload* payload);
  /// Hands the open chunk, if it holds any message, to a slot's thread (first waiting for
  /// the slot's chunk before); with options.background_chunks false, writes it at once.
  void hand_off();
  /// Waits until every chunk handed off is in the file; throws as fail() when one could not
  /// be written (the file is then closed, valid up to the chunk before).
  void settle();
  /// The Data End record, summary, summary offsets, footer and magic for the committed state
  /// (the file is `offset` bytes long).
  detail::Bytes tail() const;
  /// Closes after the write failure `err`: truncates to the last complete record, writes the
  /// tail (or failing that a bare footer) where there is room, and throws DiskFullError (for
  /// ENOSPC, EFBIG, EDQUOT) or IoError naming `what` and the outcome.
  [[noreturn]] void fail(int err, const std::string& what);
  /// \throws std::logic_error when closed.
  void ensure_open() const;

 private:
  void slot_loop(ChunkSlot& slot);
  /// Moves the gathered payloads of `c` to `released` (its chunk is done with).
  void release_gathered(PendingChunk& c);
  /// Compresses the slot's chunk and computes its records' CRC (slots do so side by side).
  void compress(ChunkSlot& slot);
  /// Writes the compressed chunk of `slot` with its message indexes, in its turn; 0 or the
  /// errno of the failed write (with `what` set).
  int write_compressed(ChunkSlot& slot, std::string& what);
  /// Starts the disk writing the whole pages written since the last call (start_writeback).
  void start_writeback();
};

}  // namespace mcap
