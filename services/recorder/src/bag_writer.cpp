#include <recorder/bag_writer.hpp>

#include <bus/type_support.hpp>

namespace msk::recorder {

std::filesystem::path split_file_path(const std::filesystem::path& first, size_t index) {
  if (index == 0) return first;
  const std::string ext = first.has_extension() ? first.extension().string() : std::string(".mcap");
  return first.parent_path() / (first.stem().string() + "_" + std::to_string(index) + ext);
}

BagWriter::BagWriter(BagOptions options) : options_(std::move(options)) { open_next(); }

BagWriter::~BagWriter() {
  try {
    close();
  } catch (...) {  // a destructor must not throw; close() reports to callers that ask
  }
}

void BagWriter::open_next() {
  const auto path = split_file_path(options_.path, files_.size());
  file_ = std::make_unique<mcap::Writer>(path, mcap::WriterOptions{
                                                   .compression = options_.compression,
                                                   .compression_level = options_.compression_level,
                                                   .chunk_size = options_.chunk_size,
                                                   .fsync_chunks = options_.fsync_chunks,
                                               });
  files_.push_back(path);
  channel_of_stream_.assign(streams_.size(), -1);
  schema_of_type_.clear();
  file_first_ns_ = -1;
}

uint32_t BagWriter::add_stream(const StreamInfo& stream) {
  if (bus::find_type_support(stream.type_name) == nullptr)
    throw RecorderError("topic '" + stream.topic + "': type '" + stream.type_name +
                        "' is not in the wire contract, so it has no schema to record");
  streams_.push_back(stream);
  channel_of_stream_.push_back(-1);
  return static_cast<uint32_t>(streams_.size() - 1);
}

const StreamInfo& BagWriter::stream(uint32_t id) const {
  if (id >= streams_.size()) throw RecorderError("unknown stream id " + std::to_string(id));
  return streams_[id];
}

uint16_t BagWriter::channel_in_file(uint32_t id) {
  if (channel_of_stream_[id] >= 0) return static_cast<uint16_t>(channel_of_stream_[id]);
  const StreamInfo& s = streams_[id];
  auto schema = schema_of_type_.find(s.type_name);
  if (schema == schema_of_type_.end()) {
    const std::string idl = self_contained_idl(*bus::find_type_support(s.type_name));
    const auto bytes = std::as_bytes(std::span(idl.data(), idl.size()));
    schema = schema_of_type_.emplace(s.type_name, file_->add_schema(s.type_name, schema_encoding, bytes)).first;
  }
  const uint16_t channel = file_->add_channel(schema->second, s.topic, message_encoding, channel_metadata(s));
  channel_of_stream_[id] = channel;
  return channel;
}

void BagWriter::write(const RecordedSample& sample) {
  if (!file_) throw RecorderError("the recording is closed");
  if (sample.stream >= streams_.size()) throw RecorderError("unknown stream id " + std::to_string(sample.stream));
  const bool too_big =
      options_.split_bytes > 0 && file_->bytes_written() + file_->open_chunk_bytes() >= options_.split_bytes;
  const bool too_long = options_.split_duration.count() > 0 && file_first_ns_ >= 0 &&
                        sample.receive_ns - file_first_ns_ >= options_.split_duration.count();
  if (too_big || too_long) split();
  const uint16_t channel = channel_in_file(sample.stream);
  if (file_first_ns_ < 0) file_first_ns_ = sample.receive_ns;
  try {
    file_->write(mcap::MessageView{
        .channel_id = channel,
        .sequence = sample.sequence,
        .log_time = static_cast<uint64_t>(sample.receive_ns),
        .publish_time = static_cast<uint64_t>(sample.source_ns),
        .data = sample.cdr,
    });
  } catch (const mcap::IoError&) {
    closed_bytes_ += file_->bytes_written();
    file_.reset();  // the writer closed itself as far as it could
    throw;
  }
  ++messages_;
}

void BagWriter::split() {
  if (!file_) throw RecorderError("the recording is closed");
  close();
  open_next();
}

void BagWriter::flush() {
  if (file_) file_->flush();
}

void BagWriter::close() {
  if (!file_) return;
  std::unique_ptr<mcap::Writer> f = std::move(file_);
  f->close();
  closed_bytes_ += f->bytes_written();
}

bool BagWriter::is_open() const noexcept { return file_ != nullptr; }

uint64_t BagWriter::bytes_written() const noexcept { return closed_bytes_ + (file_ ? file_->bytes_written() : 0); }

}  // namespace msk::recorder
