#pragma once
/// \file The hand-over from the bus thread to the disk thread: samples and commands in
/// arrival order, bounded in bytes.
#include <recorder/bag_writer.hpp>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <variant>

namespace msk::recorder {

/// A command acted on by the disk thread in order with the samples.
struct DiskCommand {
  enum class Kind { pause, resume, split, snapshot, stop } kind;
  std::string argument;
};

using QueueItem = std::variant<RecordedSample, DiskCommand>;

/// A multi-producer, single-consumer queue whose samples' payload bytes are capped.
class SampleQueue {
 public:
  explicit SampleQueue(uint64_t max_bytes) : max_bytes_(max_bytes) {}

  /// Queues a sample; false (and nothing queued) when the byte cap would be passed.
  bool push(RecordedSample sample) {
    std::lock_guard lock(mutex_);
    if (bytes_ + sample.cdr.size() > max_bytes_ && !items_.empty()) return false;
    bytes_ += sample.cdr.size();
    items_.emplace_back(std::move(sample));
    ready_.notify_one();
    return true;
  }
  /// Queues a command (never refused).
  void push(DiskCommand command) {
    std::lock_guard lock(mutex_);
    items_.emplace_back(std::move(command));
    ready_.notify_one();
  }
  /// The oldest item, waiting up to `timeout`; nullopt on timeout.
  std::optional<QueueItem> pop(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (!ready_.wait_for(lock, timeout, [&] { return !items_.empty(); })) return std::nullopt;
    QueueItem item = std::move(items_.front());
    items_.pop_front();
    if (const auto* s = std::get_if<RecordedSample>(&item)) bytes_ -= s->cdr.size();
    return item;
  }
  uint64_t bytes() const {
    std::lock_guard lock(mutex_);
    return bytes_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<QueueItem> items_;
  uint64_t bytes_ = 0;
  uint64_t max_bytes_;
};

}  // namespace msk::recorder
