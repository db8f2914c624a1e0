// The Writer's file layout: data section records, chunks, the summary and disk-full handling.
#include "writer_state.hpp"

#include "codec.hpp"

#include <unistd.h>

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
  if (const int err = detail::write_all(fd, bytes)) fail(err, what);
  offset += bytes.size();
}

void Writer::State::append(const Bytes& bytes, const std::string& what) {
  write_out(bytes, what);
  if (options.data_section_crc) data_crc = detail::crc32_update(data_crc, bytes);
}

void Writer::State::write_chunk() {
  if (chunk_messages.empty()) return;
  const Bytes& records = chunk.bytes();
  // Uncompressed chunks go out without an intermediate copy, and the output is sized once
  // (a chunk is megabytes: every copy and regrowth shows in the record throughput).
  Bytes compressed;
  if (options.compression != Compression::none)
    compressed = detail::compress(options.compression, options.compression_level, records);
  const detail::ByteSpan body = options.compression == Compression::none ? detail::ByteSpan(records) : compressed;
  size_t index_bytes = 0;
  for (const auto& [channel, entries] : chunk_messages) index_bytes += 15 + 16 * entries.size();
  Builder& out = chunk_out;
  out.bytes().clear();
  out.bytes().reserve(body.size() + 64 + index_bytes);
  const uint32_t records_crc = detail::crc32(records);
  detail::put_chunk(out, {chunk_start_time, chunk_end_time, records.size(), records_crc,
                          compression_name(options.compression), body});
  ChunkIndex index{chunk_start_time, chunk_end_time, offset, out.size(), {}, 0, compression_name(options.compression),
                   body.size(),      records.size()};
  for (const auto& [channel, entries] : chunk_messages) {
    index.message_index_offsets[channel] = offset + out.size();
    detail::put_message_index(out, channel, entries);
  }
  index.message_index_length = out.size() - index.chunk_length;
  if (options.compression == Compression::none && options.data_section_crc) {
    // The data-section CRC reuses the records' CRC instead of reading them a second time.
    const detail::ByteSpan all = out.bytes();
    const size_t head = index.chunk_length - records.size();
    uint32_t crc = detail::crc32_update(data_crc, all.first(head));
    crc = detail::crc32_combine(crc, records_crc, records.size());
    crc = detail::crc32_update(crc, all.subspan(index.chunk_length));
    write_out(out.bytes(), "a chunk");
    data_crc = crc;
  } else {
    append(out.bytes(), "a chunk");
  }

  chunk_indexes.push_back(std::move(index));
  ++live.chunk_count;
  committed = live;  // the chunk's messages are in the file now
  chunk.bytes().clear();
  chunk_messages.clear();
  if (options.fsync_chunks && ::fdatasync(fd.get()) != 0) fail(errno, "a chunk (fdatasync)");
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
  chunk.bytes().clear();
  chunk_messages.clear();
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
