#pragma once
/// \file A wake-up signal raised by vendor listener threads and awaited by readers.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace bus::detail {

/// Counts notifications; waiters block until the count moves past what they saw.
/// Observers (waitsets) are notified too.
class Signal {
 public:
  /// Raises the signal; called from vendor threads, never blocks for long.
  void notify();
  /// The current notification count.
  uint64_t generation() const;
  /// Waits until the count differs from `seen` or `deadline` passes; true if it moved.
  bool wait_past(uint64_t seen, std::chrono::steady_clock::time_point deadline) const;
  /// Adds an observer that is notified whenever this signal is.
  void add_observer(const std::shared_ptr<Signal>& observer);
  /// Removes an observer added before (no-op when absent).
  void remove_observer(const Signal* observer);
  /// Sets (or, with an empty function, clears) a hook that notify() runs synchronously
  /// on the notifying (vendor listener) thread. Clearing waits for a running call.
  void set_inline_hook(std::function<void()> hook);

 private:
  std::mutex hook_mutex_;  // held while the hook runs, so clearing it waits for the call
  std::function<void()> hook_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  uint64_t generation_ = 0;
  std::vector<std::weak_ptr<Signal>> observers_;
};

/// Calls `try_take` (returning an optional) until it yields a value or `timeout` passes,
/// sleeping on `signal` in between; the last attempt is made after the deadline.
template <class TryTake>
auto take_with_timeout(const Signal& signal, std::chrono::milliseconds timeout, TryTake&& try_take)
    -> decltype(try_take()) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const uint64_t seen = signal.generation();
    if (auto r = try_take()) return r;
    if (!signal.wait_past(seen, deadline)) return try_take();
  }
}

}  // namespace bus::detail
