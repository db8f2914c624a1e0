#include <runtime/reader_matches.hpp>

#include <bus/detail/signal.hpp>
#include <bus/reader.hpp>
#include <bus/topics.hpp>

#include <algorithm>
#include <set>
#include <utility>

namespace msk::runtime {
namespace {

/// Late joiners get every reader's newest report: a writer may start after its readers.
bus::QosSettings matches_qos() { return bus::qos_for(bus::QosProfile::model); }

std::vector<std::string> sorted_texts(const std::vector<bus::WriterGuid>& writers) {
  std::vector<std::string> out;
  out.reserve(writers.size());
  for (const auto& w : writers) out.push_back(w.to_string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

ReaderMatchReporter::ReaderMatchReporter(const bus::Participant& participant, std::string service)
    : service_(std::move(service)),
      host_(bus::host_name()),
      writer_(participant, bus::topics::matches, matches_qos()),
      wake_(std::make_shared<bus::detail::Signal>()),
      thread_([this] { run(); }) {}

ReaderMatchReporter::~ReaderMatchReporter() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
    for (const auto& w : watched_) w.changed->remove_observer(wake_.get());
  }
  wake_->notify();
  thread_.join();
}

void ReaderMatchReporter::watch(const std::string& topic, std::shared_ptr<bus::detail::Signal> changed,
                                std::function<std::vector<bus::WriterGuid>()> writers) {
  {
    std::lock_guard lock(mutex_);
    changed->add_observer(wake_);
    watched_.push_back({.topic = topic, .changed = std::move(changed), .writers = std::move(writers)});
  }
  wake_->notify();
}

void ReaderMatchReporter::run() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    // Read before looking, so a change while publishing wakes the next wait.
    const uint64_t seen = wake_->generation();
    publish_changes();
    lock.unlock();
    while (!wake_->wait_past(seen, std::chrono::steady_clock::now() + std::chrono::hours(1))) {
    }
    lock.lock();
  }
}

void ReaderMatchReporter::publish_changes() {
  for (auto& w : watched_) {
    auto now = sorted_texts(w.writers());
    if (w.published && now == w.reported) continue;
    wire::ReaderMatches m;
    m.service = service_;
    m.host = host_;
    m.topic = w.topic;
    m.writers = now;
    m.stamp_ns = bus::now_ns();
    writer_.write(m);
    w.reported = std::move(now);
    w.published = true;
  }
}

size_t wait_for_readers_matched(const bus::Participant& participant, const std::string& topic,
                                const bus::WriterGuid& writer, size_t n, std::chrono::milliseconds timeout) {
  bus::Reader<wire::ReaderMatches> reader(participant, bus::topics::matches, matches_qos());
  const std::string guid = writer.to_string();
  std::set<std::pair<std::string, std::string>> listing;  // (service, host) of the readers naming it
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const uint64_t seen = reader.signal()->generation();
    while (auto m = reader.try_take()) {
      if (m->data.topic != topic) continue;
      auto key = std::make_pair(m->data.service, m->data.host);
      if (std::find(m->data.writers.begin(), m->data.writers.end(), guid) != m->data.writers.end())
        listing.insert(std::move(key));
      else
        listing.erase(key);
    }
    if (listing.size() >= n) return listing.size();
    if (!reader.signal()->wait_past(seen, deadline)) return listing.size();
  }
}

}  // namespace msk::runtime
