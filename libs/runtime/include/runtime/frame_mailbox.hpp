#pragma once
/// \file The frames a node hands to one of its worker threads (one muscle's deformation or
/// fibres). Live (capacity 0): one slot, and a frame the worker has not started yet is replaced
/// by a newer one and counted as dropped, so a slow muscle never delays another or falls
/// behind the stream. Lossless (capacity N): up to N frames wait in order and posting waits for
/// room, so a slow worker holds its node up, and through the keep-all readers the source (the
/// stream mode of trial analysis and replays: every frame processed).
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <stop_token>

namespace msk::runtime {

/// The capacity of a worker's mailbox in a stream mode: 0 live, a few frames lossless (enough
/// that a worker finds its next frame waiting when it finishes one).
constexpr size_t mailbox_capacity(bool lossless) noexcept { return lossless ? 4 : 0; }

template <class Job>
class FrameMailbox {
 public:
  /// `capacity` 0: live; N ≥ 1: lossless with N frames queued at most.
  explicit FrameMailbox(size_t capacity = 0) : capacity_(capacity) {}

  bool lossless() const noexcept { return capacity_ > 0; }

  /// Node side: hands over `job`. Live: replaces a frame not started yet (dropped() counts
  /// it). Lossless: waits while the queue is full; returns false, without queueing, when
  /// `stop` is requested or close() was called first.
  bool post(Job job, std::stop_token stop = {}) {
    std::unique_lock lock(mutex_);
    if (capacity_ == 0) {
      if (!queue_.empty()) queue_.clear(), ++dropped_;
    } else if (!room_.wait(lock, stop, [this] { return closed_ || queue_.size() < capacity_; }) || closed_) {
      return false;
    }
    queue_.push_back(std::move(job));
    lock.unlock();
    wake_.notify_one();
    return true;
  }

  /// Worker side: waits until a frame is waiting (it stays queued); false when `stop` is
  /// requested first.
  bool wait(std::stop_token stop) {
    std::unique_lock lock(mutex_);
    return wake_.wait(lock, stop, [this] { return !queue_.empty(); }) && !stop.stop_requested();
  }

  /// Worker side: takes the oldest waiting frame (live: the only one, the newest posted) and
  /// marks the worker busy. \pre wait() returned true and only this worker takes.
  Job take() {
    std::unique_lock lock(mutex_);
    Job job = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    room_.notify_one();
    return job;
  }

  /// Worker side: the frame taken is done (its result handed over).
  void finish() {
    {
      std::lock_guard lock(mutex_);
      busy_ = false;
    }
    idle_.notify_all();
  }

  /// Wakes and refuses every post waiting for room, and any later one (the worker is going).
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    room_.notify_all();
  }

  /// Waits up to `timeout` until no frame is waiting or being worked on.
  bool wait_idle(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return idle_.wait_for(lock, timeout, [this] { return queue_.empty() && !busy_; });
  }

  /// Frames replaced before they were started (live only).
  uint64_t dropped() const {
    std::lock_guard lock(mutex_);
    return dropped_;
  }

 private:
  const size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable_any wake_, room_;  // _any: waits on stop tokens
  std::condition_variable idle_;
  std::deque<Job> queue_;
  bool busy_ = false, closed_ = false;
  uint64_t dropped_ = 0;
};

}  // namespace msk::runtime
