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
  State& s = *s_;
  s.ensure_open();
  if (message.channel_id >= s.channels.size()) {
    throw std::invalid_argument("mcap::Writer: unknown channel id " + std::to_string(message.channel_id));
  }
  // A failure of the chunk before this one is reported now (the file is then closed).
  if (s.failed.load(std::memory_order_relaxed)) s.settle();
  PendingChunk& c = s.chunk;
  const uint64_t at = c.records.size();
  detail::put_message(c.records, message);
  const bool first_in_chunk = c.messages.empty();
  c.messages[message.channel_id].emplace_back(message.log_time, at);
  if (first_in_chunk || message.log_time < c.start_time) c.start_time = message.log_time;
  if (first_in_chunk || message.log_time > c.end_time) c.end_time = message.log_time;
  Statistics& st = s.live;
  if (st.message_count == 0 || message.log_time < st.message_start_time) st.message_start_time = message.log_time;
  if (st.message_count == 0 || message.log_time > st.message_end_time) st.message_end_time = message.log_time;
  ++st.message_count;
  ++st.channel_message_counts[message.channel_id];
  if (c.records.size() >= s.options.chunk_size) s.hand_off();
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

uint64_t Writer::open_chunk_bytes() const noexcept { return s_ ? s_->chunk.records.size() + s_->pending_bytes : 0; }

const Statistics& Writer::statistics() const noexcept {
  static const Statistics kNone;
  return s_ ? s_->live : kNone;
}

const std::filesystem::path& Writer::path() const noexcept {
  static const std::filesystem::path kNone;
  return s_ ? s_->path : kNone;
}

}  // namespace mcap
