// mcap::scan: a linear pass over a possibly damaged file, one record (or chunk) in memory at
// a time, stopping at the first record that is truncated or malformed.
#include "chunk.hpp"
#include "file.hpp"

#include <mcap/reader.hpp>

#include <algorithm>
#include <cstring>

namespace mcap {
namespace {

using detail::Malformed;
using detail::Op;

class Scanner {
 public:
  Scanner(const std::filesystem::path& file, const MessageCallback& on_message)
      : file_(file), fd_(detail::open_read(file)), size_(detail::file_size(fd_, file)), on_message_(on_message) {}

  ScanReport run() {
    if (!magic_ok()) return std::move(report_);
    uint64_t at = detail::kMagic.size();
    report_.valid_end = at;
    for (;;) {
      if (at == size_) return stop(at, "the file ends without a footer (not closed, or truncated)");
      const uint64_t left = size_ - at;
      if (left < detail::kRecordPrefix) {
        return stop(at, "truncated record header (" + std::to_string(left) + " bytes left)");
      }
      std::byte prefix[detail::kRecordPrefix];
      if (!detail::read_at(fd_, file_, at, prefix, sizeof prefix)) return stop(at, "the file ends inside a record");
      uint8_t op = 0;
      uint64_t length = 0;
      detail::read_prefix(prefix, op, length);
      const std::string name = detail::op_name(op) + " record";
      if (length > left - detail::kRecordPrefix) {
        return stop(at, name + " of " + std::to_string(length) + " bytes runs past the end of the file (" +
                            std::to_string(left - detail::kRecordPrefix) + " bytes left)");
      }
      if (!header_seen_ && op != static_cast<uint8_t>(Op::header)) {
        return stop(at, "expected the Header record, found a " + name);
      }
      try {
        if (!record(op, at + detail::kRecordPrefix, length)) return std::move(report_);
      } catch (const Malformed& e) {
        return stop(at, name + ": " + e.what());
      }
      at += detail::kRecordPrefix + length;
      report_.valid_end = at;
    }
  }

 private:
  void note_stop(uint64_t at, const std::string& reason) {
    report_.stopped = "byte " + std::to_string(at) + ": " + reason;
  }
  ScanReport stop(uint64_t at, const std::string& reason) {
    note_stop(at, reason);
    return std::move(report_);
  }

  bool magic_ok() {
    std::byte magic[detail::kMagic.size()] = {};
    const size_t n = static_cast<size_t>(std::min<uint64_t>(size_, sizeof magic));
    if (!detail::read_at(fd_, file_, 0, magic, n) || std::memcmp(magic, detail::kMagic.data(), n) != 0) {
      note_stop(0, "not an MCAP file (bad magic)");
      return false;
    }
    if (n < sizeof magic) {
      note_stop(
          0, size_ == 0 ? "empty file" : "file of " + std::to_string(size_) + " bytes, too short for the MCAP magic");
      return false;
    }
    return true;
  }

  // Handles the record whose content (`length` bytes) starts at `at`; false once done.
  bool record(uint8_t op, uint64_t at, uint64_t length) {
    switch (static_cast<Op>(op)) {
      case Op::header:
        if (header_seen_) throw Malformed("a second Header record");
        detail::parse_header(read(at, length).span());
        header_seen_ = true;
        return true;
      case Op::footer:
        return footer(at, length);
      case Op::schema:
        detail::add_schema(report_.schemas, detail::parse_schema(read(at, length).span()));
        return true;
      case Op::channel:
        detail::add_channel(report_.channels, report_.schemas, detail::parse_channel(read(at, length).span()));
        return true;
      case Op::message: {
        const detail::Buffer content = read(at, length);
        const detail::MessageRef m = detail::parse_message(content.span());
        const auto it = report_.channels.find(m.channel_id);
        if (it == report_.channels.end()) {
          throw Malformed("message on channel " + std::to_string(m.channel_id) + ", which is not defined before it");
        }
        deliver(it->second, m);
        return true;
      }
      case Op::chunk:
        chunk(read(at, length));
        return true;
      case Op::metadata:
        report_.metadata.push_back(detail::parse_metadata(read(at, length).span()));
        return true;
      default:
        return true;  // indexes, summary records, attachments and unknown opcodes: skipped
    }
  }

  bool footer(uint64_t at, uint64_t length) {
    detail::parse_footer(read(at, length).span());
    const uint64_t end = at + length;
    std::byte magic[detail::kMagic.size()];
    if (size_ - end != sizeof magic || !detail::read_at(fd_, file_, end, magic, sizeof magic) ||
        std::memcmp(magic, detail::kMagic.data(), sizeof magic) != 0) {
      throw Malformed("not followed by the trailing magic at the end of the file");
    }
    report_.has_footer = true;
    report_.valid_end = size_;
    return false;
  }

  void chunk(const detail::Buffer& content) {
    const detail::ChunkRecord record = detail::parse_chunk(content.span());
    const detail::Buffer records = detail::open_chunk(record);
    detail::ChunkContents contents = detail::check_chunk(records.span(), report_.schemas, report_.channels);
    report_.schemas = std::move(contents.schemas);
    report_.channels = std::move(contents.channels);
    ++report_.complete_chunks;
    detail::for_each_chunk_message(records.span(),
                                   [&](const detail::MessageRef& m) { deliver(report_.channels.at(m.channel_id), m); });
  }

  void deliver(const Channel& channel, const detail::MessageRef& m) {
    ++report_.messages;
    if (on_message_) on_message_(channel, detail::to_message(m));
  }

  detail::Buffer read(uint64_t at, uint64_t length) { return detail::read_buffer(fd_, file_, at, length); }

  const std::filesystem::path& file_;
  detail::Fd fd_;
  uint64_t size_ = 0;
  const MessageCallback& on_message_;
  ScanReport report_;
  bool header_seen_ = false;
};

}  // namespace

ScanReport scan(const std::filesystem::path& file, const MessageCallback& on_message) {
  return Scanner(file, on_message).run();
}

}  // namespace mcap
