#pragma once
/// \file Test support for the recorder: a writer for every wire type, an untyped tap that
/// logs what arrives per (topic, writer), and comparisons of such logs.
#include <harness/bus_fixture.hpp>

#include <bus/untyped.hpp>
#include <recorder/recording.hpp>
#include <bus/waitset.hpp>
#include <bus/writer.hpp>
#include <wire/testing.hpp>
#include <wire/types.hpp>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>
#include <vector>

namespace msk::recorder::testing {

using Bytes = std::vector<std::byte>;

/// Samples per (topic, writer) in arrival order, with a time per sample.
class ByteLog {
 public:
  struct Entry {
    Bytes bytes;
    int64_t time_ns = 0;
    bool transient_local = false;
    int64_t source_ns = 0;
  };
  using Key = std::tuple<std::string, std::array<uint8_t, 16>>;

  void add(const std::string& topic, const bus::WriterGuid& writer, Bytes bytes, int64_t t, bool transient_local,
           int64_t source_ns) {
    streams_[{topic, writer.bytes}].push_back(Entry{std::move(bytes), t, transient_local, source_ns});
  }
  /// Puts each writer's samples in its writing order (source stamps): a DDS take hands out a
  /// keyed topic's samples instance by instance.
  ByteLog in_writing_order() const {
    ByteLog out = *this;
    for (auto& [k, v] : out.streams_)
      std::stable_sort(v.begin(), v.end(), [](const Entry& a, const Entry& b) { return a.source_ns < b.source_ns; });
    return out;
  }
  size_t total() const {
    size_t n = 0;
    for (const auto& [k, v] : streams_) n += v.size();
    return n;
  }
  /// Per topic, the byte sequences of its writers (writer identities differ on replay).
  std::map<std::string, std::multiset<std::vector<Bytes>>> by_topic() const {
    std::map<std::string, std::multiset<std::vector<Bytes>>> out;
    for (const auto& [k, v] : streams_) {
      std::vector<Bytes> seq;
      for (const auto& e : v) seq.push_back(e.bytes);
      out[std::get<0>(k)].insert(std::move(seq));
    }
    return out;
  }
  bool same_streams_as(const ByteLog& other) const { return by_topic() == other.by_topic(); }
  /// A description of the topics whose streams differ.
  std::string difference(const ByteLog& other) const {
    const auto a = by_topic(), b = other.by_topic();
    std::ostringstream out;
    std::set<std::string> topics;
    for (const auto& [t, s] : a) topics.insert(t);
    for (const auto& [t, s] : b) topics.insert(t);
    for (const auto& t : topics) {
      const auto ia = a.find(t), ib = b.find(t);
      const size_t na = ia == a.end() ? 0 : ia->second.size(), nb = ib == b.end() ? 0 : ib->second.size();
      if (ia == a.end() || ib == b.end() || ia->second != ib->second) {
        out << t << ": " << na << " vs " << nb << " writers;";
        if (ia != a.end() && ib != b.end() && na == nb)
          for (auto x = ia->second.begin(), y = ib->second.begin(); x != ia->second.end(); ++x, ++y) {
            out << " " << x->size() << " vs " << y->size() << " samples";
            for (size_t i = 0; i < std::min(x->size(), y->size()); ++i)
              if ((*x)[i] != (*y)[i]) {
                const Bytes &p = (*x)[i], &q = (*y)[i];
                size_t at = 0;
                while (at < std::min(p.size(), q.size()) && p[at] == q[at]) ++at;
                out << " (sample " << i << ": " << p.size() << " vs " << q.size() << " bytes, first difference at byte "
                    << at << ")";
                break;
              }
          }
        out << "\n";
      }
    }
    return out.str();
  }
  /// For the timed (volatile) samples: |replayed gap - recorded gap| between consecutive
  /// samples in recorded order (ns). This log is the replay; each of its streams is matched
  /// to the recorded stream with the same bytes.
  std::vector<double> gap_errors_ns(const ByteLog& recorded) const {
    std::vector<std::pair<int64_t, int64_t>> pairs;  // (recorded time, replayed time)
    for (const auto& [key, replay] : streams_) {
      for (const auto& [rkey, rec] : recorded.streams_) {
        if (std::get<0>(rkey) != std::get<0>(key) || rec.size() != replay.size() || rec.empty() ||
            rec.front().bytes != replay.front().bytes || rec.back().bytes != replay.back().bytes)
          continue;
        for (size_t i = 0; i < rec.size(); ++i)
          if (!rec[i].transient_local) pairs.emplace_back(rec[i].time_ns, replay[i].time_ns);
        break;
      }
    }
    std::sort(pairs.begin(), pairs.end());
    std::vector<double> errors;
    for (size_t i = 1; i < pairs.size(); ++i)
      errors.push_back(std::abs(
          static_cast<double>((pairs[i].second - pairs[i - 1].second) - (pairs[i].first - pairs[i - 1].first))));
    return errors;
  }

 private:
  std::map<Key, std::vector<Entry>> streams_;
};

/// A topic the publishers write: its name, type and whether it plays the model role.
struct TestTopic {
  std::string topic, type_name;
  bool model = false;
};

/// One reliable keep-all writer per wire type (transient-local for the model types).
class Publishers {
 public:
  explicit Publishers(const bus::Participant& p) { add_all(p, static_cast<AllTypes*>(nullptr)); }

  static bool is_model_topic(const std::string& topic) {
    return topic.find("ModelInfo") != std::string::npos || topic.find("MeshPart") != std::string::npos ||
           topic.find("MarkerSet") != std::string::npos;
  }
  /// The frame stream QoS kept all (exclusive ownership, as the product's streams and as
  /// recordings replay them), transient-local for the model topics.
  static bus::QosSettings qos_of(const std::string& topic) {
    auto q = bus::keep_all(bus::qos_for(bus::QosProfile::stream));
    if (is_model_topic(topic)) q.durability = bus::Durability::transient_local;
    return q;
  }
  /// A second writer of MarkerFrame samples (another participant), to check per-writer order.
  void add_second_marker_writer(const bus::Participant& p) {
    const std::string topic = msk::testing::topic_for_type("rec/", "msk::MarkerFrame");
    auto w = std::make_shared<bus::Writer<wire::MarkerFrame>>(p, topic, qos_of(topic));
    writers_.push_back({[w](uint32_t seed) { w->write(wire::testing::make_sample<wire::MarkerFrame>(seed + 500, 4)); },
                        [w] { return w->matched(); }});
  }
  const std::vector<TestTopic>& topics() const { return topics_; }
  size_t writers() const { return writers_.size(); }
  /// The topics whose writers have fewer than `n` readers (for failure messages).
  std::string unmatched(size_t n) const {
    std::string out;
    for (size_t i = 0; i < writers_.size(); ++i)
      if (writers_[i].matched() < n) out += (i < topics_.size() ? topics_[i].topic : "second writer") + " ";
    return out;
  }
  bool wait_for_readers(size_t n, std::chrono::milliseconds timeout) const {
    return msk::testing::wait_until(
        [&] { return std::all_of(writers_.begin(), writers_.end(), [&](const auto& w) { return w.matched() >= n; }); },
        timeout);
  }
  /// Writes one sample per writer per round, with uneven gaps between rounds; returns the count.
  size_t publish_rounds(int rounds) {
    size_t n = 0;
    for (int r = 0; r < rounds; ++r) {
      for (auto& w : writers_) {
        w.write(static_cast<uint32_t>(r + 1));
        ++n;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(3 + r % 4));  // pacing the source, not waiting on it
    }
    return n;
  }

 private:
  template <class... T>
  struct TypeList {};
  using AllTypes = TypeList<MSK_WIRE_TOPIC_TYPES>;
  struct TypedWriter {
    std::function<void(uint32_t)> write;
    std::function<size_t()> matched;
  };
  template <class... T>
  void add_all(const bus::Participant& p, TypeList<T...>*) {
    (add<T>(p), ...);
  }
  template <class T>
  void add(const bus::Participant& p) {
    const std::string type = bus::type_support<T>().type_name;
    const std::string topic = msk::testing::topic_for_type("rec/", type);
    auto w = std::make_shared<bus::Writer<T>>(p, topic, qos_of(topic));
    topics_.push_back({topic, type, is_model_topic(topic)});
    writers_.push_back(
        {[w](uint32_t seed) { w->write(wire::testing::make_sample<T>(seed, 3)); }, [w] { return w->matched(); }});
  }
  std::vector<TestTopic> topics_;
  std::vector<TypedWriter> writers_;
};

/// Untyped keep-all readers of the topics, logging what arrives (take time as the time).
class Tap {
 public:
  Tap(const bus::Participant& p, const std::vector<TestTopic>& topics) {
    for (const auto& t : topics) {
      readers_.push_back(std::make_unique<bus::UntypedReader>(p, t.topic, t.type_name, Publishers::qos_of(t.topic)));
      waitset_.attach(*readers_.back());
    }
    thread_ = std::thread([this] { run(); });
  }
  ~Tap() {
    stop_ = true;
    thread_.join();
  }
  size_t count() const {
    std::lock_guard lock(mutex_);
    return log_.total();
  }
  bool wait_for(size_t n, std::chrono::milliseconds timeout) const {
    return msk::testing::wait_until([&] { return count() >= n; }, timeout);
  }
  /// What arrived, each writer's samples in writing order.
  ByteLog log() const {
    std::lock_guard lock(mutex_);
    return log_.in_writing_order();
  }
  /// Waits until the readers have matched `n` writers in all.
  bool wait_for_writers(size_t n, std::chrono::milliseconds timeout) const {
    return msk::testing::wait_until(
        [&] {
          size_t m = 0;
          for (const auto& r : readers_) m += r->matched();
          return m >= n;
        },
        timeout);
  }

 private:
  void run() {
    while (!stop_) {
      waitset_.wait(std::chrono::milliseconds(20));
      for (auto& r : readers_)
        while (auto s = r->try_take()) {
          std::lock_guard lock(mutex_);
          log_.add(s->topic, s->info.writer, std::move(s->cdr), s->info.receive_stamp_ns,
                   Publishers::is_model_topic(s->topic), s->info.source_stamp_ns);
        }
    }
  }
  std::vector<std::unique_ptr<bus::UntypedReader>> readers_;
  bus::WaitSet waitset_;
  mutable std::mutex mutex_;
  ByteLog log_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// The recorded messages per (topic, writer), read back from the files; their log times in
/// file order into `log_times` when given.
inline ByteLog recorded_log(const std::vector<std::filesystem::path>& files, std::vector<int64_t>* log_times = nullptr) {
  ByteLog log;
  read_recording(files, [&](const PlaybackSample& s) {
    log.add(s.stream->topic, s.stream->writer, s.message->data, static_cast<int64_t>(s.message->log_time),
            s.stream->qos.durability == bus::Durability::transient_local,
            static_cast<int64_t>(s.message->publish_time));
    if (log_times) log_times->push_back(static_cast<int64_t>(s.message->log_time));
    return true;
  });
  return log;
}

}  // namespace msk::recorder::testing
