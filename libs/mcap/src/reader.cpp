// mcap::Reader: a complete file through its footer and summary; messages chunk by chunk.
#include "chunk.hpp"
#include "file.hpp"

#include <mcap/reader.hpp>

#include <algorithm>
#include <cstring>

namespace mcap {

using detail::ByteSpan;
using detail::kRecordPrefix;
using detail::Malformed;
using detail::Op;

struct Reader::State {
  std::filesystem::path path;
  detail::Fd fd;
  uint64_t size = 0;
  uint64_t summary_start = 0;
  Summary summary;
  std::vector<const ChunkIndex*> chunks_in_file_order;

  [[noreturn]] void error(uint64_t at, const std::string& reason) const {
    throw FormatError(path.string(), at, reason);
  }

  // Reads [at, at + size); a read past the end is a FormatError at `at`.
  detail::Buffer read(uint64_t at, uint64_t size, const std::string& what) const {
    try {
      return detail::read_buffer(fd, path, at, size);
    } catch (const Malformed& e) {
      error(at, what + ": " + e.what());
    }
  }

  void read_footer_and_summary();
  void summary_record(uint8_t op, ByteSpan content, std::vector<detail::MetadataIndex>& metadata);
  void read_metadata(const detail::MetadataIndex& index);
};

void Reader::State::read_footer_and_summary() {
  // Leading magic, header prefix, footer and trailing magic.
  constexpr uint64_t kMinSize = detail::kMagic.size() + kRecordPrefix + 8 + detail::kFooterAndMagic;
  if (size < kMinSize) error(0, "file of " + std::to_string(size) + " bytes is too short for a closed MCAP file");
  const detail::Buffer head = read(0, detail::kMagic.size() + kRecordPrefix, "the magic");
  if (std::memcmp(head.data.get(), detail::kMagic.data(), detail::kMagic.size()) != 0) {
    error(0, "not an MCAP file (bad magic)");
  }
  if (head.data[detail::kMagic.size()] != std::byte{static_cast<uint8_t>(Op::header)}) {
    error(detail::kMagic.size(), "the first record is not a Header");
  }
  const uint64_t footer_at = size - detail::kFooterAndMagic;
  const detail::Buffer tail = read(footer_at, detail::kFooterAndMagic, "the footer");
  if (std::memcmp(tail.data.get() + kRecordPrefix + detail::kFooterContent, detail::kMagic.data(),
                  detail::kMagic.size()) != 0) {
    error(size - detail::kMagic.size(),
          "no MCAP magic at the end of the file (not closed, or truncated: use mcap::scan or mcap::recover)");
  }
  uint8_t op = 0;
  uint64_t length = 0;
  detail::read_prefix(tail.data.get(), op, length);
  if (op != static_cast<uint8_t>(Op::footer) || length != detail::kFooterContent) {
    error(footer_at, "no Footer record before the trailing magic");
  }
  const detail::Footer footer = detail::parse_footer(tail.span().subspan(kRecordPrefix, detail::kFooterContent));
  if (footer.summary_start == 0) {
    error(footer_at, "the file has no summary section (not closed cleanly: use mcap::scan or mcap::recover)");
  }
  if (footer.summary_start < detail::kMagic.size() + kRecordPrefix || footer.summary_start > footer_at) {
    error(footer_at, "footer summary_start " + std::to_string(footer.summary_start) + " is outside the file");
  }
  if (footer.summary_offset_start != 0 &&
      (footer.summary_offset_start < footer.summary_start || footer.summary_offset_start > footer_at)) {
    error(footer_at,
          "footer summary_offset_start " + std::to_string(footer.summary_offset_start) + " is outside the summary");
  }
  summary_start = footer.summary_start;
  const detail::Buffer section = read(summary_start, footer_at - summary_start, "the summary section");
  if (footer.summary_crc != 0) {
    uint32_t crc = detail::crc32(section.span());
    crc = detail::crc32_update(crc, tail.span().first(kRecordPrefix + 16));
    if (crc != footer.summary_crc) {
      error(summary_start, "summary CRC mismatch (computed " + std::to_string(crc) + ", the footer says " +
                               std::to_string(footer.summary_crc) + ")");
    }
  }
  std::vector<detail::MetadataIndex> metadata;
  try {
    detail::for_each_record(section.span(), [&](uint8_t rop, uint64_t at, ByteSpan content) {
      try {
        summary_record(rop, content, metadata);
      } catch (const Malformed& e) {
        error(summary_start + at, detail::op_name(rop) + " record in the summary: " + e.what());
      }
    });
  } catch (const detail::RecordOverrun& e) {
    error(summary_start + e.at, std::string("summary section: ") + e.what());
  }
  for (const auto& index : metadata) read_metadata(index);
  for (const ChunkIndex& c : summary.chunk_indexes) chunks_in_file_order.push_back(&c);
  std::stable_sort(
      chunks_in_file_order.begin(), chunks_in_file_order.end(),
      [](const ChunkIndex* a, const ChunkIndex* b) { return a->chunk_start_offset < b->chunk_start_offset; });
}

void Reader::State::summary_record(uint8_t op, ByteSpan content, std::vector<detail::MetadataIndex>& metadata) {
  // A record at [offset, offset + length) must lie in the data section, after the magic.
  const auto in_data_section = [&](uint64_t offset, uint64_t length) {
    return offset >= detail::kMagic.size() && length >= kRecordPrefix &&
           length - kRecordPrefix <= detail::kMaxRecordBytes && offset <= summary_start &&
           length <= summary_start - offset;
  };
  switch (static_cast<Op>(op)) {
    case Op::schema:
      detail::add_schema(summary.schemas, detail::parse_schema(content));
      break;
    case Op::channel:
      detail::add_channel(summary.channels, summary.schemas, detail::parse_channel(content));
      break;
    case Op::statistics:
      if (summary.statistics) throw Malformed("a second Statistics record");
      summary.statistics = detail::parse_statistics(content);
      break;
    case Op::chunk_index: {
      ChunkIndex c = detail::parse_chunk_index(content);
      if (!in_data_section(c.chunk_start_offset, c.chunk_length)) {
        throw Malformed("chunk at byte " + std::to_string(c.chunk_start_offset) + " of length " +
                        std::to_string(c.chunk_length) + " is not inside the data section");
      }
      summary.chunk_indexes.push_back(std::move(c));
      break;
    }
    case Op::metadata_index: {
      detail::MetadataIndex m = detail::parse_metadata_index(content);
      if (!in_data_section(m.offset, m.length)) {
        throw Malformed("metadata at byte " + std::to_string(m.offset) + " of length " + std::to_string(m.length) +
                        " is not inside the data section");
      }
      metadata.push_back(std::move(m));
      break;
    }
    case Op::summary_offset:
    case Op::attachment_index:
      break;
    case Op::header:
    case Op::footer:
    case Op::message:
    case Op::chunk:
    case Op::message_index:
    case Op::attachment:
    case Op::metadata:
    case Op::data_end:
      throw Malformed("not allowed in the summary section");
    default:
      break;  // unknown opcodes are skipped
  }
}

void Reader::State::read_metadata(const detail::MetadataIndex& index) {
  const detail::Buffer record = read(index.offset, index.length, "Metadata record");
  uint8_t op = 0;
  uint64_t length = 0;
  detail::read_prefix(record.data.get(), op, length);
  if (op != static_cast<uint8_t>(Op::metadata) || length != index.length - kRecordPrefix) {
    error(index.offset, "the metadata index points at a " + detail::op_name(op) + " record of " +
                            std::to_string(length) + " bytes, not a Metadata record of " +
                            std::to_string(index.length - kRecordPrefix));
  }
  try {
    Metadata m = detail::parse_metadata(record.span().subspan(kRecordPrefix));
    if (m.name != index.name) throw Malformed("named \"" + m.name + "\", its index says \"" + index.name + "\"");
    summary.metadata.push_back(std::move(m));
  } catch (const Malformed& e) {
    error(index.offset, std::string("Metadata record: ") + e.what());
  }
}

Reader::Reader(const std::filesystem::path& file) : s_(std::make_unique<State>()) {
  s_->path = file;
  s_->fd = detail::open_read(file);
  s_->size = detail::file_size(s_->fd, file);
  s_->read_footer_and_summary();
}

Reader::~Reader() = default;

const Summary& Reader::summary() const noexcept { return s_->summary; }

void Reader::for_each_message(const MessageCallback& on_message) const {
  const State& s = *s_;
  for (const ChunkIndex* index : s.chunks_in_file_order) {
    const uint64_t at = index->chunk_start_offset;
    const detail::Buffer record = s.read(at, index->chunk_length, "Chunk record");
    uint8_t op = 0;
    uint64_t length = 0;
    detail::read_prefix(record.data.get(), op, length);
    if (op != static_cast<uint8_t>(Op::chunk) || length != index->chunk_length - kRecordPrefix) {
      s.error(at, "the chunk index points at a " + detail::op_name(op) + " record of " + std::to_string(length) +
                      " bytes, not a Chunk record of " + std::to_string(index->chunk_length - kRecordPrefix));
    }
    detail::Buffer records;
    detail::ChunkContents contents;
    try {
      const detail::ChunkRecord chunk = detail::parse_chunk(record.span().subspan(kRecordPrefix));
      if (chunk.compression != index->compression) {
        throw Malformed("compression \"" + chunk.compression + "\", its index says \"" + index->compression + "\"");
      }
      records = detail::open_chunk(chunk);
      contents = detail::check_chunk(records.span(), s.summary.schemas, s.summary.channels);
    } catch (const Malformed& e) {
      s.error(at, std::string("Chunk record: ") + e.what());
    }
    detail::for_each_chunk_message(records.span(), [&](const detail::MessageRef& m) {
      if (on_message) on_message(contents.channels.at(m.channel_id), detail::to_message(m));
    });
  }
}

}  // namespace mcap
