#pragma once
// A FIFO-fair pool of CPU slots shared by the muscle workers. std::counting_semaphore
// admits waiters in no particular order, so with fewer slots than muscles some muscles
// were starved (4 muscles on 1 slot got 54/115/93/79 frames in the same window). Here a
// waiter draws a ticket and is admitted in ticket order whenever a slot is free, so the
// muscles take turns.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <stop_token>

namespace msk::wrapping {

/// `count` slots granted first come, first served. Thread-safe; a waiter can be cancelled
/// through its stop token (a worker being stopped must not wait for a busy slot).
class FairSlots {
 public:
  /// Precondition: count >= 1.
  explicit FairSlots(int count) : free_(count) {}
  FairSlots(const FairSlots&) = delete;
  FairSlots& operator=(const FairSlots&) = delete;

  /// Blocks until a slot is granted to this caller, after every caller that asked before
  /// it. Returns false (holding no slot) as soon as `stop` is requested while waiting.
  bool acquire(std::stop_token stop) {
    std::unique_lock lock(mutex_);
    const uint64_t ticket = next_ticket_++;
    queue_.push_back(ticket);
    const bool granted = changed_.wait(lock, std::move(stop), [&] { return free_ > 0 && queue_.front() == ticket; });
    erase(ticket);
    if (granted) --free_;
    // Either way the front of the queue may have changed: let the next ticket check.
    changed_.notify_all();
    return granted;
  }

  /// Gives back a slot granted by acquire().
  void release() {
    {
      std::lock_guard lock(mutex_);
      ++free_;
    }
    changed_.notify_all();
  }

  /// Holds a slot for a scope: acquires on construction, releases on destruction.
  class Lease {
   public:
    Lease(FairSlots& slots, std::stop_token stop) : slots_(slots), held_(slots.acquire(std::move(stop))) {}
    ~Lease() {
      if (held_) slots_.release();
    }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    /// False when the wait was cancelled: no slot is held.
    explicit operator bool() const { return held_; }

   private:
    FairSlots& slots_;
    bool held_;
  };

 private:
  /// Removes `ticket` from the waiting queue (the granted front, or a cancelled waiter
  /// anywhere in it). Precondition: mutex_ is held and the ticket is queued.
  void erase(uint64_t ticket) {
    for (auto it = queue_.begin(); it != queue_.end(); ++it)
      if (*it == ticket) {
        queue_.erase(it);
        return;
      }
  }

  std::mutex mutex_;
  // _any: only it waits on a stop token, which is how a stopping worker is cancelled.
  std::condition_variable_any changed_;
  int free_;
  uint64_t next_ticket_ = 0;
  std::deque<uint64_t> queue_;  ///< waiting tickets, oldest first (at most one per worker)
};

}  // namespace msk::wrapping
