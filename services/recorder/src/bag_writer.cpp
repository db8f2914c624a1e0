#include <recorder/bag_writer.hpp>
#include <recorder/scene.hpp>

#include <bus/type_support.hpp>
#include <cdr/stream.hpp>

namespace msk::recorder {

std::filesystem::path split_file_path(const std::filesystem::path& first, size_t index) {
  if (index == 0) return first;
  const std::string ext = first.has_extension() ? first.extension().string() : std::string(".mcap");
  return first.parent_path() / (first.stem().string() + "_" + std::to_string(index) + ext);
}

BagWriter::BagWriter(BagOptions options) : options_(std::move(options)) {
  if (options_.foxglove_scene) {
    scene_ = std::make_unique<SceneBuilder>();
    scene_sequence_.assign(scene_channels().size(), 0);
  }
  open_next();
}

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
  scene_channel_.assign(scene_ ? scene_channels().size() : 0, -1);
  schema_of_type_.clear();
  file_first_ns_ = -1;
}

uint32_t BagWriter::add_stream(const StreamInfo& stream) {
  if (bus::find_type_support(stream.type_name) == nullptr && !scene_schema(stream.type_name))
    throw RecorderError("topic '" + stream.topic + "': type '" + stream.type_name +
                        "' is neither in the wire contract nor a scene type, so it has no schema to record");
  streams_.push_back(stream);
  channel_of_stream_.push_back(-1);
  return static_cast<uint32_t>(streams_.size() - 1);
}

const StreamInfo& BagWriter::stream(uint32_t id) const {
  if (id >= streams_.size()) throw RecorderError("unknown stream id " + std::to_string(id));
  return streams_[id];
}

uint16_t BagWriter::schema_in_file(const std::string& type_name) {
  auto schema = schema_of_type_.find(type_name);
  if (schema == schema_of_type_.end()) {
    const auto* wire = bus::find_type_support(type_name);
    const std::string idl = wire ? self_contained_idl(*wire) : std::string(*scene_schema(type_name));
    const auto bytes = std::as_bytes(std::span(idl.data(), idl.size()));
    schema = schema_of_type_.emplace(type_name, file_->add_schema(type_name, schema_encoding, bytes)).first;
  }
  return schema->second;
}

uint16_t BagWriter::channel_in_file(uint32_t id) {
  if (channel_of_stream_[id] >= 0) return static_cast<uint16_t>(channel_of_stream_[id]);
  const StreamInfo& s = streams_[id];
  const uint16_t channel =
      file_->add_channel(schema_in_file(s.type_name), s.topic, message_encoding, channel_metadata(s));
  channel_of_stream_[id] = channel;
  return channel;
}

void BagWriter::write_message(uint16_t channel, const RecordedSample& sample, uint32_t sequence,
                              std::span<const std::byte> data) {
  try {
    file_->write(mcap::MessageView{
        .channel_id = channel,
        .sequence = sequence,
        .log_time = static_cast<uint64_t>(sample.receive_ns),
        .publish_time = static_cast<uint64_t>(sample.source_ns),
        .data = data,
    });
  } catch (const mcap::IoError&) {
    closed_bytes_ += file_->bytes_written();
    file_.reset();  // the writer closed itself as far as it could
    throw;
  }
}

void BagWriter::write_scene(const RecordedSample& sample) {
  const StreamInfo& in = streams_[sample.stream];
  std::vector<SceneMessage> scene;
  try {
    scene = scene_->add(in.type_name, sample.cdr, sample.receive_ns);
  } catch (const cdr::CdrError& e) {
    // The sample itself is kept as received; only its picture is missing.
    if (scene_failures_++ == 0)
      scene_error_ = "topic '" + in.topic + "', sample at log time " + std::to_string(sample.receive_ns) +
                     " ns: no scene: " + e.what();
    return;
  }
  for (const SceneMessage& m : scene) {
    int32_t& channel = scene_channel_[m.channel];
    if (channel < 0) {
      const SceneChannel& c = scene_channels()[m.channel];
      // The metadata of a stream with no writer, so that readers of recordings take the
      // scene channels like any other (the player leaves them out).
      const StreamInfo stream{.topic = c.topic, .type_name = c.type_name};
      channel = file_->add_channel(schema_in_file(c.type_name), c.topic, message_encoding, channel_metadata(stream));
    }
    write_message(static_cast<uint16_t>(channel), sample, ++scene_sequence_[m.channel], m.cdr);
    ++scene_messages_;
  }
}

uint16_t BagWriter::prepare(const RecordedSample& sample) {
  if (!file_) throw RecorderError("the recording is closed");
  if (sample.stream >= streams_.size()) throw RecorderError("unknown stream id " + std::to_string(sample.stream));
  const bool too_big =
      options_.split_bytes > 0 && file_->bytes_written() + file_->open_chunk_bytes() >= options_.split_bytes;
  const bool too_long = options_.split_duration.count() > 0 && file_first_ns_ >= 0 &&
                        sample.receive_ns - file_first_ns_ >= options_.split_duration.count();
  if (too_big || too_long) split();
  const uint16_t channel = channel_in_file(sample.stream);
  if (file_first_ns_ < 0) file_first_ns_ = sample.receive_ns;
  return channel;
}

void BagWriter::write(const RecordedSample& sample) {
  const uint16_t channel = prepare(sample);
  write_message(channel, sample, sample.sequence, sample.cdr);
  ++messages_;
  if (scene_) write_scene(sample);
}

void BagWriter::write_owned(RecordedSample& sample) {
  // Below this a copy costs less than a piece of its own in the chunk's writev.
  constexpr size_t kKeptBytes = 64 * 1024;
  if (scene_ || options_.compression != mcap::Compression::none || sample.cdr.size() < kKeptBytes) {
    write(sample);
    return;
  }
  const uint16_t channel = prepare(sample);
  try {
    file_->write_payload(
        mcap::MessageView{
            .channel_id = channel,
            .sequence = sample.sequence,
            .log_time = static_cast<uint64_t>(sample.receive_ns),
            .publish_time = static_cast<uint64_t>(sample.source_ns),
        },
        mcap::Payload{.bytes = std::move(sample.cdr), .tag = sample.stream});
  } catch (const mcap::IoError&) {
    closed_bytes_ += file_->bytes_written();
    file_.reset();  // the writer closed itself as far as it could
    throw;
  }
  ++messages_;
}

void BagWriter::take_released(std::vector<mcap::Payload>& out) {
  for (mcap::Payload& p : released_) out.push_back(std::move(p));
  released_.clear();
  if (file_) file_->take_released(out);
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
  f->take_released(released_);
  closed_bytes_ += f->bytes_written();
}

bool BagWriter::is_open() const noexcept { return file_ != nullptr; }

uint64_t BagWriter::bytes_written() const noexcept { return closed_bytes_ + (file_ ? file_->bytes_written() : 0); }

}  // namespace msk::recorder
