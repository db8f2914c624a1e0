// The Writer's file layout: data section records, chunks, the summary and disk-full handling.
#include "writer_state.hpp"

#include "codec.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <stdexcept>

namespace mcap {

using detail::Builder;
using detail::Bytes;
using detail::Op;

void Writer::State::start() {
  Builder b;
  b.raw(detail::kMagic);
  detail::put_header(b, {options.profile, options.library});
  if (const int err = detail::write_all(fd, b.bytes())) {
    detail::truncate_to(fd, 0);
    fd.close();
    const bool full = err == ENOSPC || err == EFBIG || err == EDQUOT;
    const std::string msg =
        detail::errno_text(path, full ? "disk full writing the header" : "cannot write the header", err);
    if (full) throw DiskFullError(msg);
    throw IoError(msg);
  }
  if (options.data_section_crc) data_crc = detail::crc32(b.bytes());
  offset = b.size();
  open = true;
}

void Writer::State::write_out(const Bytes& bytes, const std::string& what) {
  settle();  // a record written straight to the file goes after the chunk before it
  if (const int err = detail::write_all(fd, bytes)) fail(err, what);
  offset += bytes.size();
}

void Writer::State::append(const Bytes& bytes, const std::string& what) {
  write_out(bytes, what);
  if (options.data_section_crc) data_crc = detail::crc32_update(data_crc, bytes);
}

void PendingChunk::pieces(std::vector<detail::ByteSpan>& out) const {
  const detail::ByteSpan all(records.bytes().data(), records.size());
  uint64_t from = 0;
  for (const auto& [at, payload] : gathered) {
    out.push_back(all.subspan(from, at - from));
    out.emplace_back(payload.bytes);
    from = at;
  }
  out.push_back(all.subspan(from));
}

void PendingChunk::clear() {
  records.bytes().clear();
  gathered.clear();
  gathered_bytes = 0;
  messages.clear();
}

void Writer::State::release_gathered(PendingChunk& c) {
  if (c.gathered.empty()) return;
  std::lock_guard lock(mutex);
  for (auto& [at, payload] : c.gathered) released.push_back(std::move(payload));
  c.gathered.clear();
}

void Writer::State::add_message(const MessageView& message, Payload* payload) {
  ensure_open();
  if (message.channel_id >= channels.size()) {
    throw std::invalid_argument("mcap::Writer: unknown channel id " + std::to_string(message.channel_id));
  }
  // A failure of the chunk before this one is reported now (the file is then closed).
  if (failed.load(std::memory_order_relaxed)) settle();
  PendingChunk& c = chunk;
  const uint64_t at = c.size();
  if (payload != nullptr) {
    detail::put_message_head(c.records, message, payload->bytes.size());
    c.gathered_bytes += payload->bytes.size();
    c.gathered.emplace_back(c.records.size(), std::move(*payload));
  } else {
    detail::put_message(c.records, message);
  }
  const bool first_in_chunk = c.messages.empty();
  c.messages[message.channel_id].emplace_back(message.log_time, at);
  if (first_in_chunk || message.log_time < c.start_time) c.start_time = message.log_time;
  if (first_in_chunk || message.log_time > c.end_time) c.end_time = message.log_time;
  Statistics& st = live;
  if (st.message_count == 0 || message.log_time < st.message_start_time) st.message_start_time = message.log_time;
  if (st.message_count == 0 || message.log_time > st.message_end_time) st.message_end_time = message.log_time;
  ++st.message_count;
  ++st.channel_message_counts[message.channel_id];
  if (c.size() >= options.chunk_size) hand_off();
}

Writer::State::~State() {
  {
    std::lock_guard lock(mutex);
    quit = true;
  }
  changed.notify_all();
  for (ChunkSlot& slot : slots)
    if (slot.thread.joinable()) slot.thread.join();
}

void Writer::State::hand_off() {
  if (chunk.messages.empty()) return;
  if (slots.empty()) slots = std::vector<ChunkSlot>(std::max(1u, options.chunk_threads));
  ChunkSlot& slot = slots[next_seq % slots.size()];
  {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return !slot.busy; });
  }
  if (failed.load(std::memory_order_relaxed)) settle();  // throws
  ++live.chunk_count;
  chunk.stats = live;
  std::swap(chunk, slot.chunk);
  chunk.clear();
  slot.seq = next_seq++;
  pending_bytes += slot.chunk.size();
  if (!options.background_chunks) {
    compress(slot);
    std::string what;
    const int err = write_compressed(slot, what);
    ++written_seq;
    if (err != 0) fail(err, what);
    return;
  }
  if (!slot.thread.joinable()) slot.thread = std::thread([this, &slot] { slot_loop(slot); });
  {
    std::lock_guard lock(mutex);
    slot.busy = true;
  }
  changed.notify_all();
}

void Writer::State::settle() {
  std::unique_lock lock(mutex);
  changed.wait(lock, [&] { return written_seq == next_seq; });
  if (!failed) return;
  failed = false;
  const int err = failed_errno;
  const std::string what = failed_what;
  lock.unlock();
  fail(err, what);
}

void Writer::State::slot_loop(ChunkSlot& slot) {
  std::unique_lock lock(mutex);
  for (;;) {
    changed.wait(lock, [&] { return slot.busy || quit; });
    if (!slot.busy) return;
    lock.unlock();
    int err = 0;
    std::string what;
    try {
      compress(slot);
    } catch (const std::exception& e) {  // the codec: out of memory; closed as after a write error
      err = EIO;
      what = std::string("a chunk (") + e.what() + ")";
    }
    lock.lock();
    // Chunks go into the file in the order they were handed off; after a failure the ones
    // behind it are dropped (the file ends at the last complete chunk).
    changed.wait(lock, [&] { return written_seq == slot.seq; });
    if (err == 0 && !failed) {
      lock.unlock();
      err = write_compressed(slot, what);
      lock.lock();
    }
    if (err != 0 && !failed) {
      failed_errno = err;
      failed_what = std::move(what);
      failed = true;
    }
    ++written_seq;
    slot.busy = false;
    changed.notify_all();
  }
}

void Writer::State::compress(ChunkSlot& slot) {
  slot.pieces.clear();
  slot.pieces.emplace_back();  // the head, once the body's size is known
  if (options.compression == Compression::none) {
    // The body is the records where they lie, gathered payloads included: no copy of them,
    // and their CRC, once computed, serves the chunk and the data section.
    slot.chunk.pieces(slot.pieces);
    uint32_t crc = 0;
    for (size_t i = 1; i < slot.pieces.size(); ++i) crc = detail::crc32_update(crc, slot.pieces[i]);
    slot.records_crc = slot.body_crc = crc;
    slot.body = {};
    return;
  }
  const Bytes& records = slot.chunk.records.bytes();  // nothing gathered: write_payload copies
  if (!slot.compressor)
    slot.compressor = std::make_unique<detail::Compressor>(options.compression, options.compression_level);
  slot.body = slot.compressor->compress(records);
  slot.pieces.push_back(slot.body);
  slot.records_crc = detail::crc32(records);
  if (options.data_section_crc) slot.body_crc = detail::crc32(slot.body);
}

int Writer::State::write_compressed(ChunkSlot& slot, std::string& what) {
  PendingChunk& pending = slot.chunk;
  const uint64_t records_size = pending.size();
  const uint64_t body_size = options.compression == Compression::none ? records_size : slot.body.size();
  // The body goes out from where it lies (the records themselves when uncompressed, large
  // payloads from their own buffers), between a head and the message indexes: one writev,
  // no copy of the megabytes behind a header.
  Builder& head = slot.head;
  head.bytes().clear();
  detail::put_chunk_head(
      head,
      {pending.start_time, pending.end_time, records_size, slot.records_crc, compression_name(options.compression), {}},
      body_size);
  const uint64_t at = offset;
  const uint64_t chunk_length = head.size() + body_size;
  ChunkIndex index{pending.start_time, pending.end_time, at, chunk_length, {}, 0, compression_name(options.compression),
                   body_size,          records_size};
  Builder& out = slot.tail;
  out.bytes().clear();
  for (const auto& [channel, entries] : pending.messages) {
    index.message_index_offsets[channel] = at + chunk_length + out.size();
    detail::put_message_index(out, channel, entries);
  }
  index.message_index_length = out.size();
  slot.pieces.front() = head.bytes();
  slot.pieces.emplace_back(out.bytes());
  const int err = detail::write_all(fd, slot.pieces);
  slot.pieces.pop_back();
  if (err != 0) {
    what = "a chunk";
    return err;
  }
  if (options.data_section_crc) {
    const uint32_t crc = detail::crc32_combine(detail::crc32_update(data_crc, head.bytes()), slot.body_crc, body_size);
    data_crc = detail::crc32_update(crc, out.bytes());
  }
  offset += chunk_length + out.size();
  chunk_indexes.push_back(std::move(index));
  committed = pending.stats;  // the chunk's messages are in the file now
  pending_bytes -= records_size;
  release_gathered(pending);
  if (options.fsync_chunks && ::fdatasync(fd.get()) != 0) {
    what = "a chunk (fdatasync)";
    return errno;
  }
  if (options.start_writeback && !options.fsync_chunks) start_writeback();
  return 0;
}

void Writer::State::start_writeback() {
  // Whole pages only: the partial last page is written again by the next chunk, and a page
  // under writeback that is written to may make that write wait for the disk.
  constexpr uint64_t kPage = 4096;
  const uint64_t end = offset / kPage * kPage;
  if (end <= writeback_from) return;
  // Advisory: a file system without it still gets everything written by the close's sync,
  // which reports any error.
  ::sync_file_range(fd.get(), static_cast<off_t>(writeback_from), static_cast<off_t>(end - writeback_from),
                    SYNC_FILE_RANGE_WRITE);
  writeback_from = end;
}

Bytes Writer::State::tail() const {
  Builder b;
  detail::put_data_end(b, options.data_section_crc ? data_crc : 0);
  const size_t summary_begin = b.size();
  std::vector<detail::SummaryOffset> groups;
  const auto group = [&](Op op, auto&& put) {
    const size_t begin = b.size();
    put();
    if (b.size() > begin) groups.push_back({static_cast<uint8_t>(op), offset + begin, b.size() - begin});
  };
  group(Op::schema, [&] {
    for (const Schema& s : schemas) detail::put_schema(b, s);
  });
  group(Op::channel, [&] {
    for (const Channel& c : channels) detail::put_channel(b, c);
  });
  group(Op::statistics, [&] { detail::put_statistics(b, committed); });
  group(Op::metadata_index, [&] {
    for (const auto& m : metadata_indexes) detail::put_metadata_index(b, m);
  });
  group(Op::chunk_index, [&] {
    for (const ChunkIndex& c : chunk_indexes) detail::put_chunk_index(b, c);
  });
  const size_t offsets_begin = b.size();
  for (const auto& g : groups) detail::put_summary_offset(b, g);
  detail::put_footer(b, {offset + summary_begin, groups.empty() ? 0 : offset + offsets_begin, 0});
  // The summary CRC covers the summary, the summary offsets and the footer up to its CRC.
  Bytes& bytes = b.bytes();
  const uint32_t crc =
      detail::crc32(std::span(bytes).subspan(summary_begin, bytes.size() - summary_begin - sizeof(uint32_t)));
  for (int i = 0; i < 4; ++i) bytes[bytes.size() - 4 + i] = std::byte(static_cast<uint8_t>(crc >> (8 * i)));
  b.raw(detail::kMagic);
  return bytes;
}

void Writer::State::fail(int err, const std::string& what) {
  open = false;
  chunk.clear();
  pending_bytes = 0;
  live = committed;
  std::string outcome;
  if (detail::truncate_to(fd, offset) != 0) {
    outcome = "could not truncate the partial record";
  } else if (detail::write_all(fd, tail()) == 0) {
    outcome = "summary and footer written";
  } else {
    Builder bare;
    detail::put_data_end(bare, options.data_section_crc ? data_crc : 0);
    detail::put_footer(bare, {0, 0, 0});
    bare.raw(detail::kMagic);
    if (detail::truncate_to(fd, offset) == 0 && detail::write_all(fd, bare.bytes()) == 0) {
      outcome = "footer without summary written (mcap::recover indexes it)";
    } else {
      detail::truncate_to(fd, offset);
      outcome = "no room for a footer (mcap::recover indexes it)";
    }
  }
  fd.close();
  const bool full = err == ENOSPC || err == EFBIG || err == EDQUOT;
  const std::string msg = detail::errno_text(path, (full ? "disk full writing " : "cannot write ") + what, err) +
                          "; closed, the file keeps everything up to byte " + std::to_string(offset) + ", " + outcome;
  if (full) throw DiskFullError(msg);
  throw IoError(msg);
}

void Writer::State::ensure_open() const {
  if (!open) throw std::logic_error("mcap::Writer: " + path.string() + " is closed");
}

}  // namespace mcap
