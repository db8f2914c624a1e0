#include <recorder/recording.hpp>

#include <mcap/reader.hpp>

#include <algorithm>
#include <map>
#include <optional>
#include <tuple>

namespace msk::recorder {
namespace {

struct StopReading {};

/// Maps the channels of each file to the recording's stream ids.
class StreamTable {
 public:
  explicit StreamTable(RecordingIndex& index) : index_(index) {}
  void start_file() { by_channel_.clear(); }
  uint32_t stream_of(const mcap::Channel& c, const std::map<uint16_t, mcap::Schema>& schemas) {
    const auto known = by_channel_.find(c.id);
    if (known != by_channel_.end()) return known->second;
    const auto schema = schemas.find(c.schema_id);
    StreamInfo s = stream_from_channel(c, schema == schemas.end() ? std::string() : schema->second.name);
    const auto key = std::make_tuple(s.topic, s.type_name, s.writer.bytes);
    auto it = ids_.find(key);
    if (it == ids_.end()) {
      it = ids_.emplace(key, static_cast<uint32_t>(index_.streams.size())).first;
      index_.streams.push_back(std::move(s));
    }
    by_channel_[c.id] = it->second;
    return it->second;
  }

 private:
  RecordingIndex& index_;
  std::map<uint16_t, uint32_t> by_channel_;
  std::map<std::tuple<std::string, std::string, std::array<uint8_t, 16>>, uint32_t> ids_;
};

/// The file opened through its summary, or nothing when it has none (a file a crash left):
/// the caller then scans it. Each file's summary is read once.
std::optional<mcap::Reader> open_indexed(const std::filesystem::path& file) {
  try {
    return std::optional<mcap::Reader>(std::in_place, file);
  } catch (const mcap::FormatError&) {
    return std::nullopt;
  }
}

}  // namespace

RecordingIndex read_recording(const std::vector<std::filesystem::path>& files,
                              const std::function<bool(const PlaybackSample&)>& on_sample,
                              const std::function<void(const std::string&)>& on_note) {
  RecordingIndex index;
  StreamTable table(index);
  try {
    for (const auto& file : files) {
      table.start_file();
      if (auto reader = open_indexed(file)) {
        const auto& schemas = reader->summary().schemas;
        index.chunks += reader->summary().chunk_indexes.size();
        reader->for_each_message([&](const mcap::Channel& c, const mcap::Message& m) {
          const uint32_t id = table.stream_of(c, schemas);
          if (!on_sample(PlaybackSample{.stream = &index.streams[id], .stream_id = id, .message = &m}))
            throw StopReading{};
        });
        continue;
      }
      // The scan hands out channels without their schemas; the type comes from the channel's
      // "dds.type" metadata, which every channel we record carries.
      const std::map<uint16_t, mcap::Schema> schemas;
      const mcap::ScanReport report = mcap::scan(file, [&](const mcap::Channel& c, const mcap::Message& m) {
        const uint32_t id = table.stream_of(c, schemas);
        if (!on_sample(PlaybackSample{.stream = &index.streams[id], .stream_id = id, .message = &m}))
          throw StopReading{};
      });
      index.chunks += report.complete_chunks;
      if (on_note)
        on_note(file.string() + " has no summary (not closed; read by a scan up to byte " +
                std::to_string(report.valid_end) + (report.stopped ? ", " + *report.stopped : std::string()) +
                "; `msk-bag recover` rebuilds its index)");
    }
  } catch (const StopReading&) {
  }
  return index;
}

RecordingExtent describe_recording(const std::vector<std::filesystem::path>& files) {
  RecordingExtent out;
  RecordingIndex index;
  StreamTable table(index);
  bool any = false;
  const auto span = [&](uint64_t first, uint64_t last) {
    out.start_ns = any ? std::min(out.start_ns, static_cast<int64_t>(first)) : static_cast<int64_t>(first);
    out.end_ns = any ? std::max(out.end_ns, static_cast<int64_t>(last)) : static_cast<int64_t>(last);
    any = true;
  };
  for (const auto& file : files) {
    table.start_file();
    if (const auto reader = open_indexed(file)) {
      const auto& sum = reader->summary();
      for (const auto& [id, c] : sum.channels) table.stream_of(c, sum.schemas);
      if (sum.statistics && sum.statistics->message_count > 0) {
        span(sum.statistics->message_start_time, sum.statistics->message_end_time);
        out.messages += sum.statistics->message_count;
      }
      continue;
    }
    const std::map<uint16_t, mcap::Schema> none;
    mcap::scan(file, [&](const mcap::Channel& c, const mcap::Message& m) {
      table.stream_of(c, none);
      span(m.log_time, m.log_time);
      ++out.messages;
    });
  }
  out.streams = std::move(index.streams);
  return out;
}

}  // namespace msk::recorder
