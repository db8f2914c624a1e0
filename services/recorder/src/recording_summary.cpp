#include <recorder/bag_writer.hpp>
#include <recorder/recording.hpp>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <system_error>

namespace msk::recorder {

double TopicSummary::rate_hz() const {
  if (messages < 2 || last_ns <= first_ns) return 0;
  return static_cast<double>(messages - 1) / (static_cast<double>(last_ns - first_ns) * 1e-9);
}

std::vector<std::filesystem::path> recording_files(const std::filesystem::path& first) {
  std::vector<std::filesystem::path> files{first};
  for (size_t k = 1;; ++k) {
    const auto next = split_file_path(first, k);
    std::error_code ec;
    if (!std::filesystem::exists(next, ec)) break;
    files.push_back(next);
  }
  return files;
}

RecordingSummary summarise_recording(const std::vector<std::filesystem::path>& files) {
  RecordingSummary out{.files = files};
  std::map<std::string, TopicSummary> topics;
  std::map<std::string, std::set<uint32_t>> writers;
  bool first = true;
  const RecordingIndex index = read_recording(
      files,
      [&](const PlaybackSample& s) {
        const auto t = static_cast<int64_t>(s.message->log_time);
        TopicSummary& topic = topics[s.stream->topic];
        if (topic.messages == 0) {
          topic.topic = s.stream->topic;
          topic.type_name = s.stream->type_name;
          topic.first_ns = t;
          topic.reliability = s.stream->qos.reliability == bus::Reliability::reliable ? "reliable" : "best_effort";
          topic.durability =
              s.stream->qos.durability == bus::Durability::transient_local ? "transient_local" : "volatile";
        }
        topic.first_ns = std::min(topic.first_ns, t);
        topic.last_ns = std::max(topic.last_ns, t);
        ++topic.messages;
        topic.bytes += s.message->data.size();
        writers[s.stream->topic].insert(s.stream_id);
        out.start_ns = first ? t : std::min(out.start_ns, t);
        out.end_ns = first ? t : std::max(out.end_ns, t);
        first = false;
        ++out.messages;
        out.bytes += s.message->data.size();
        return true;
      },
      [&](const std::string& note) { out.notes.push_back(note); });
  out.chunks = index.chunks;
  for (auto& [name, t] : topics) {
    t.writers = writers[name].size();
    out.topics.push_back(std::move(t));
  }
  for (const auto& f : files) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(f, ec);
    if (!ec) out.file_bytes += size;
  }
  return out;
}

std::string format_summary(const RecordingSummary& s) {
  std::string out;
  char line[512];
  const double duration = s.messages > 0 ? static_cast<double>(s.end_ns - s.start_ns) * 1e-9 : 0.0;
  for (const auto& f : s.files) out += "file:      " + f.string() + "\n";
  std::snprintf(line, sizeof line,
                "size:      %.3f MB on disk, %.3f MB of samples\nduration:  %.3f s\nmessages:  %llu in %llu chunks\n"
                "topics:    %zu\n",
                static_cast<double>(s.file_bytes) * 1e-6, static_cast<double>(s.bytes) * 1e-6, duration,
                static_cast<unsigned long long>(s.messages), static_cast<unsigned long long>(s.chunks),
                s.topics.size());
  out += line;
  std::snprintf(line, sizeof line, "  %-22s %-24s %8s %7s %10s %10s  %s\n", "topic", "type", "messages", "writers",
                "rate (Hz)", "size (MB)", "qos");
  out += line;
  for (const auto& t : s.topics) {
    std::snprintf(line, sizeof line, "  %-22s %-24s %8llu %7zu %10.2f %10.3f  %s, %s\n", t.topic.c_str(),
                  t.type_name.c_str(), static_cast<unsigned long long>(t.messages), t.writers, t.rate_hz(),
                  static_cast<double>(t.bytes) * 1e-6, t.reliability.c_str(), t.durability.c_str());
    out += line;
  }
  for (const auto& n : s.notes) out += "note: " + n + "\n";
  return out;
}

}  // namespace msk::recorder
