// The Writer's public interface over Writer::State (writer_state.cpp).
#include "writer_state.hpp"

#include <unistd.h>

#include <cerrno>
#include <stdexcept>

namespace mcap {

Writer::Writer(const std::filesystem::path& file, WriterOptions options) : s_(std::make_unique<State>()) {
  s_->path = file;
  s_->options = std::move(options);
  s_->fd = detail::open_write(file);
  s_->start();
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): the destructor cannot report; close() can
  }
}

Writer::Writer(Writer&&) noexcept = default;

Writer& Writer::operator=(Writer&& o) noexcept {
  if (this != &o) {
    try {
      close();
    } catch (...) {  // NOLINT(bugprone-empty-catch): as in the destructor
    }
    s_ = std::move(o.s_);
  }
  return *this;
}

uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, std::span<const std::byte> data) {
  if (!s_) throw std::logic_error("mcap::Writer: moved from");
  s_->ensure_open();
  if (s_->schemas.size() >= UINT16_MAX) throw std::length_error("mcap::Writer: more than 65535 schemas");
  Schema schema{static_cast<uint16_t>(s_->schemas.size() + 1), name, encoding, {data.begin(), data.end()}};
  detail::Builder b;
  detail::put_schema(b, schema);
  s_->append(b.bytes(), "schema " + name);
  s_->schemas.push_back(std::move(schema));
  ++s_->live.schema_count;
  ++s_->committed.schema_count;
  return s_->schemas.back().id;
}

uint16_t Writer::add_channel(uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                             const std::map<std::string, std::string>& metadata) {
  if (!s_) throw std::logic_error("mcap::Writer: moved from");
  s_->ensure_open();
  if (schema_id > s_->schemas.size()) {
    throw std::invalid_argument("mcap::Writer: channel " + topic + ": unknown schema id " + std::to_string(schema_id));
  }
  if (s_->channels.size() > UINT16_MAX) throw std::length_error("mcap::Writer: more than 65536 channels");
  Channel channel{static_cast<uint16_t>(s_->channels.size()), schema_id, topic, message_encoding, metadata};
  detail::Builder b;
  detail::put_channel(b, channel);
  s_->append(b.bytes(), "channel " + topic);
  s_->channels.push_back(std::move(channel));
  ++s_->live.channel_count;
  ++s_->committed.channel_count;
  return s_->channels.back().id;
}

void Writer::write(const MessageView& message) {
  if (!s_) throw std::logic_error("mcap::Writer: moved from");
  s_->add_message(message, nullptr);
}

void Writer::write_payload(const MessageView& message, Payload&& payload) {
  if (!s_) throw std::logic_error("mcap::Writer: moved from");
  MessageView m = message;
  m.data = payload.bytes;
  // Compressed, the codec reads the records from one buffer: the bytes are copied there.
  if (s_->options.compression != Compression::none) {
    s_->add_message(m, nullptr);
    std::lock_guard lock(s_->mutex);
    s_->released.push_back(std::move(payload));
    return;
  }
  s_->add_message(m, &payload);
}

void Writer::take_released(std::vector<Payload>& out) {
  if (!s_) return;
  std::lock_guard lock(s_->mutex);
  for (Payload& p : s_->released) out.push_back(std::move(p));
  s_->released.clear();
}

void Writer::write_metadata(const Metadata& metadata) {
  if (!s_) throw std::logic_error("mcap::Writer: moved from");
  s_->ensure_open();
  detail::Builder b;
  detail::put_metadata(b, metadata);
  s_->settle();  // the pending chunk comes before it in the file
  const uint64_t at = s_->offset;
  s_->append(b.bytes(), "metadata " + metadata.name);
  s_->metadata_indexes.push_back({at, b.size(), metadata.name});
  ++s_->live.metadata_count;
  ++s_->committed.metadata_count;
}

void Writer::flush() {
  if (!s_) throw std::logic_error("mcap::Writer: moved from");
  s_->ensure_open();
  s_->hand_off();
  s_->settle();
}

void Writer::close() {
  if (!s_ || !s_->open) return;
  State& s = *s_;
  s.hand_off();
  s.settle();
  const detail::Bytes tail = s.tail();
  if (const int err = detail::write_all(s.fd, tail)) s.fail(err, "the summary");
  // A closed recording is on the disk, not only in the page cache (one sync per file).
  if ((s.options.fsync_chunks || s.options.sync_on_close) && ::fdatasync(s.fd.get()) != 0)
    s.fail(errno, "the summary (fdatasync)");
  s.open = false;
  s.offset += tail.size();
  if (const int err = s.fd.close()) throw IoError(detail::errno_text(s.path, "cannot close", err));
}

bool Writer::is_open() const noexcept { return s_ && s_->open; }

uint64_t Writer::bytes_written() const noexcept { return s_ ? s_->offset.load() : 0; }

uint64_t Writer::open_chunk_bytes() const noexcept { return s_ ? s_->chunk.size() + s_->pending_bytes : 0; }

const Statistics& Writer::statistics() const noexcept {
  static const Statistics kNone;
  return s_ ? s_->live : kNone;
}

const std::filesystem::path& Writer::path() const noexcept {
  static const std::filesystem::path kNone;
  return s_ ? s_->path : kNone;
}

}  // namespace mcap
