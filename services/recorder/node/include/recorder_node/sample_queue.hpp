#pragma once
/// \file The hand-over from the bus thread to the disk thread: samples and commands in
/// arrival order, bounded in bytes, and the written samples' buffers on their way back.
#include <recorder/bag_writer.hpp>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace msk::recorder {

/// A command acted on by the disk thread in order with the samples.
struct DiskCommand {
  enum class Kind { pause, resume, split, snapshot, stop } kind;
  std::string argument;
};

using QueueItem = std::variant<RecordedSample, DiskCommand>;

/// A written sample's buffer going back to the bus thread, with the stream it came from
/// (so it is reused for samples of the same topic, of about its size).
using SpareBuffer = std::pair<uint32_t, std::vector<std::byte>>;

/// A multi-producer, single-consumer queue whose samples' payload bytes are capped. The
/// bytes of a sample count from its push until the consumer releases it (written), so the
/// cap bounds what is held in memory, not only what waits.
class SampleQueue {
 public:
  explicit SampleQueue(uint64_t max_bytes) : max_bytes_(max_bytes) {}

  /// Queues the samples of `batch` in order (and clears it); returns how many were refused
  /// because the byte cap would be passed.
  size_t push(std::vector<RecordedSample>& batch) {
    size_t refused = 0;
    {
      std::lock_guard lock(mutex_);
      for (RecordedSample& s : batch) {
        if (bytes_ + s.cdr.size() > max_bytes_ && bytes_ > 0) {
          ++refused;
          continue;
        }
        bytes_ += s.cdr.size();
        items_.emplace_back(std::move(s));
      }
    }
    batch.clear();
    ready_.notify_one();  // one wake-up per batch, not per sample
    return refused;
  }
  /// Queues a command (never refused).
  void push(DiskCommand command) {
    {
      std::lock_guard lock(mutex_);
      items_.emplace_back(std::move(command));
    }
    ready_.notify_one();
  }
  /// Moves every queued item to `out` (empty on entry), waiting up to `timeout` for one;
  /// false on timeout. The two vectors swap, so each keeps the other's capacity: no
  /// allocation per item under the malloc arena the bus thread and the writers share.
  bool pop_all(std::vector<QueueItem>& out, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (!ready_.wait_for(lock, timeout, [&] { return !items_.empty(); })) return false;
    out.swap(items_);
    return true;
  }
  /// The consumer is done with samples of `bytes` payload bytes; `spares` (cleared) are
  /// their buffers, kept for the producer up to a bound.
  void release(uint64_t bytes, std::vector<SpareBuffer>& spares) {
    std::lock_guard lock(mutex_);
    bytes_ -= bytes;
    for (SpareBuffer& b : spares) {
      if (spare_bytes_ + b.second.capacity() > kMaxSpareBytes) break;
      spare_bytes_ += b.second.capacity();
      spares_.push_back(std::move(b));
    }
    spares.clear();
  }
  /// The buffers released so far, moved to `out` (appended).
  void take_spares(std::vector<SpareBuffer>& out) {
    std::lock_guard lock(mutex_);
    for (SpareBuffer& b : spares_) out.push_back(std::move(b));
    spares_.clear();
    spare_bytes_ = 0;
  }
  /// Payload bytes queued or being written.
  uint64_t bytes() const {
    std::lock_guard lock(mutex_);
    return bytes_;
  }

 private:
  /// Enough for a few chunks of samples in flight; beyond it buffers are freed.
  static constexpr uint64_t kMaxSpareBytes = 64ull << 20;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::vector<QueueItem> items_;
  uint64_t bytes_ = 0;
  uint64_t max_bytes_;
  std::vector<SpareBuffer> spares_;
  uint64_t spare_bytes_ = 0;
};

}  // namespace msk::recorder
