#include <recorder_node/topic_readers.hpp>

#include <bus/errors.hpp>
#include <bus/type_support.hpp>
#include <runtime/reader_matches.hpp>

#include <algorithm>

namespace msk::recorder {
namespace {

/// The most one take holds of a reader's backlog (take_reader says why).
constexpr size_t kMaxTakeSamples = 4096;
constexpr uint64_t kMaxTakeBytes = 16u << 20;

}  // namespace

TopicReaders::TopicReaders(const bus::Participant& participant, TopicSelection selection, std::set<std::string> never,
                           std::set<std::array<uint8_t, 12>> own, std::function<int64_t()> log_clock)
    : participant_(participant),
      selection_(std::move(selection)),
      never_(std::move(never)),
      own_(std::move(own)),
      log_clock_(std::move(log_clock)) {}

bool TopicReaders::is_own(const bus::WriterGuid& w) const {
  std::array<uint8_t, 12> prefix{};
  std::copy(w.bytes.begin(), w.bytes.begin() + 12, prefix.begin());
  return own_.contains(prefix);
}

void TopicReaders::discover(const std::function<void(const std::string&)>& on_note) {
  std::map<std::string, std::vector<bus::DiscoveredWriter>> by_topic;
  for (auto& w : participant_.discovered_writers()) {
    if (is_own(w.guid)) continue;
    writers_[w.guid.to_string()] = w;
    by_topic[w.topic].push_back(std::move(w));
  }
  for (const auto& [topic, writers] : by_topic) {
    if (handled_.contains(topic) || never_.contains(topic) || !selection_.matches(topic)) continue;
    handled_.insert(topic);
    const std::string& type = writers.front().type_name;
    if (bus::find_type_support(type) == nullptr) {
      if (on_note) {
        std::string note = "topic '" + topic + "' has type '";
        note += type;
        note += "', which is not in the wire contract: not recorded";
        on_note(note);
      }
      continue;
    }
    // The reader must match every writer: reliable only if all are, transient-local only if
    // all are, exclusive as the writers are (a kind that must be equal; exclusive when any is:
    // a deployment with hot standbys, whose replicas it records as their readers see them);
    // keep-all so a burst is never overwritten before it is taken.
    bus::QosSettings qos{
        .reliability = bus::Reliability::reliable, .durability = bus::Durability::transient_local, .history_depth = 0};
    for (const auto& w : writers) {
      if (w.reliability == bus::Reliability::best_effort) qos.reliability = bus::Reliability::best_effort;
      if (w.durability == bus::Durability::volatile_) qos.durability = bus::Durability::volatile_;
      if (w.ownership == bus::Ownership::exclusive) qos.ownership = bus::Ownership::exclusive;
    }
    try {
      auto r = std::make_unique<TopicReader>(TopicReader{.topic = topic, .type_name = type, .qos = qos});
      r->reader = std::make_unique<bus::UntypedReader>(participant_, topic, type, qos);
      waitset_.attach(*r->reader);
      if (matches_) matches_->watch(*r->reader);
      std::lock_guard lock(readers_mutex_);
      readers_.push_back(std::move(r));
      topic_count_ = readers_.size();
    } catch (const bus::BusError& e) {
      if (on_note) on_note("topic '" + topic + "': no reader: " + e.what());
    }
  }
}

std::pair<uint32_t, uint32_t> TopicReaders::count_sample_locked(TopicReader& r, const bus::SampleInfo& info) {
  // A topic has a writer or a few: a scan of them beats a map keyed by topic text per sample.
  for (const auto& [writer, id] : r.stream_of_writer)
    if (writer == info.writer.bytes) return {id, ++counts_[id]};
  const auto key = std::make_tuple(r.topic, info.writer.bytes);
  const auto it = stream_ids_.find(key);
  const uint32_t id = it != stream_ids_.end() ? it->second : add_stream_locked(r, info);
  r.stream_of_writer.emplace_back(info.writer.bytes, id);
  return {id, ++counts_[id]};
}

uint32_t TopicReaders::add_stream_locked(const TopicReader& r, const bus::SampleInfo& info) {
  StreamInfo s{.topic = r.topic,
               .type_name = r.type_name,
               .writer = info.writer,
               .qos = r.qos,
               .dds_sequence = info.sequence_number != 0};
  s.qos.history_depth = -1;
  auto w = writers_.find(info.writer.to_string());
  if (w == writers_.end()) {
    for (auto& d : participant_.discovered_writers()) writers_[d.guid.to_string()] = d;
    w = writers_.find(info.writer.to_string());
  }
  if (w != writers_.end()) {
    s.qos.reliability = w->second.reliability;
    s.qos.durability = w->second.durability;
    s.qos.history_depth = w->second.history_depth;
    s.qos.ownership = w->second.ownership;
  }
  const auto id = static_cast<uint32_t>(streams_.size());
  streams_.push_back(std::move(s));
  counts_.push_back(0);
  uint32_t reader = 0;
  while (readers_[reader].get() != &r) ++reader;
  reader_of_stream_.push_back(reader);
  stream_ids_.emplace(std::make_tuple(r.topic, info.writer.bytes), id);
  return id;
}

size_t TopicReaders::take_reader(TopicReader& r) {
  // A backlog is taken a bounded share at a time: taken whole while the writers go on, its
  // samples would reach the disk thread only once they pause (tenths of a second of 1 KB
  // frames), each in a newly allocated buffer since none comes back meanwhile. One writer's
  // samples stay in order (a later take holds later ones), except across the instances of a
  // keyed topic whose backlog is longer than the bound.
  size_t n = 0;
  uint64_t bytes = 0;
  for (;;) {
    if (n >= kMaxTakeSamples || bytes >= kMaxTakeBytes) {
      more_waiting_ = true;
      break;
    }
    if (r.taken.size() == n) r.taken.emplace_back();
    Taken& t = r.taken[n];
    if (t.cdr.capacity() == 0 && !r.spares.empty()) {
      r.spare_bytes -= r.spares.back().capacity();
      t.cdr = std::move(r.spares.back());
      r.spares.pop_back();
    }
    if (!r.reader->try_take_into(t.cdr, t.info)) break;
    if (is_own(t.info.writer)) continue;  // its slot (and buffer) is taken into again
    bytes += t.cdr.size();
    ++n;
  }
  // A take hands out a keyed topic's samples instance by instance; each writer's own order
  // is its sequence numbers (or, where the vendor does not tell them, its source stamps).
  const auto before = [](const Taken& a, const Taken& b) {
    if (a.info.writer.bytes != b.info.writer.bytes) return a.info.writer.bytes < b.info.writer.bytes;
    if (a.info.sequence_number != 0 && b.info.sequence_number != 0)
      return a.info.sequence_number < b.info.sequence_number;
    return a.info.source_stamp_ns < b.info.source_stamp_ns;
  };
  const auto end = r.taken.begin() + static_cast<std::ptrdiff_t>(n);
  if (!std::is_sorted(r.taken.begin(), end, before)) std::stable_sort(r.taken.begin(), end, before);
  return n;
}

size_t TopicReaders::take_all(std::vector<SpareBuffer>& spares,
                              const std::function<void(std::vector<RecordedSample>&)>& on_batch) {
  // Small enough that the disk thread starts on a backlog early, large enough that the
  // hand-over's lock and wake-up are paid per batch, not per sample.
  constexpr size_t kBatch = 256;
  {
    std::lock_guard lock(streams_mutex_);
    // As many as one bounded take needs (a buffer freed here is allocated again in the next
    // take, both under the one malloc arena the writers' threads use too).
    for (SpareBuffer& b : spares) {
      TopicReader& r = *readers_[reader_of_stream_.at(b.first)];
      if (r.spares.size() >= kMaxTakeSamples || r.spare_bytes + b.second.capacity() > 2 * kMaxTakeBytes) continue;
      r.spare_bytes += b.second.capacity();
      r.spares.push_back(std::move(b.second));
    }
  }
  spares.clear();
  more_waiting_ = false;
  size_t total = 0;
  std::vector<RecordedSample>& batch = batch_;
  for (auto& r : readers_) {
    const size_t n = take_reader(*r);
    for (size_t i = 0; i < n;) {
      const size_t end = std::min(n, i + kBatch);
      {
        std::lock_guard lock(streams_mutex_);
        for (; i < end; ++i) {
          Taken& t = r->taken[i];
          const auto [id, count] = count_sample_locked(*r, t.info);
          batch.push_back(
              {.stream = id,
               // The bus stamped it when taken; a given clock stamps it instead.
               .receive_ns = log_clock_ ? log_clock_() : t.info.receive_stamp_ns,
               .source_ns = t.info.source_stamp_ns,
               .sequence = t.info.sequence_number != 0 ? static_cast<uint32_t>(t.info.sequence_number) : count,
               .cdr = std::move(t.cdr)});
        }
      }
      total += batch.size();
      on_batch(batch);
      batch.clear();
    }
  }
  return total;
}

std::map<std::string, uint64_t> TopicReaders::samples_by_topic() const {
  std::lock_guard lock(streams_mutex_);
  std::map<std::string, uint64_t> by_topic;
  for (size_t i = 0; i < counts_.size(); ++i) by_topic[streams_[i].topic] += counts_[i];
  return by_topic;
}

size_t TopicReaders::matched_writers(const std::string& topic) const {
  std::lock_guard lock(readers_mutex_);
  for (const auto& r : readers_)
    if (r->topic == topic) return r->reader->matched();
  return 0;
}

size_t TopicReaders::matched_writers() const {
  std::lock_guard lock(readers_mutex_);
  size_t n = 0;
  for (const auto& r : readers_) n += r->reader->matched();
  return n;
}

StreamInfo TopicReaders::stream(uint32_t id) const {
  std::lock_guard lock(streams_mutex_);
  return streams_.at(id);
}

size_t TopicReaders::streams() const {
  std::lock_guard lock(streams_mutex_);
  return streams_.size();
}

}  // namespace msk::recorder
