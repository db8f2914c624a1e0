#pragma once
/// \file The monotonic clock that decides behaviour (rate limits, windows, leases, backoff),
/// as a function a component is given, and a manual clock for tests to advance instead of
/// sleeping.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>

namespace msk::timing {

using TimePoint = std::chrono::steady_clock::time_point;

/// Reads the time. An empty Clock stands for the steady clock (see or_steady).
using Clock = std::function<TimePoint()>;

/// The steady clock.
inline TimePoint steady_now() { return std::chrono::steady_clock::now(); }

/// `clock`, or the steady clock when `clock` is empty.
inline Clock or_steady(Clock clock) { return clock ? std::move(clock) : Clock(&steady_now); }

/// A clock that moves only when told: tests advance it past a window or a lease. Copies of
/// clock() share its time; it may be read from several threads.
class ManualClock {
 public:
  /// Starts at `start` (far enough from the epoch that a component subtracting a period
  /// from now stays in range).
  explicit ManualClock(TimePoint start = TimePoint(std::chrono::hours(1)))
      : ns_(std::make_shared<std::atomic<int64_t>>(
            std::chrono::duration_cast<std::chrono::nanoseconds>(start.time_since_epoch()).count())) {}

  /// The time now.
  TimePoint now() const { return TimePoint(std::chrono::nanoseconds(ns_->load())); }
  /// Moves the time forward by `d` (negative durations are a test's error; they are not checked).
  void advance(std::chrono::nanoseconds d) { ns_->fetch_add(d.count()); }
  /// This clock as a Clock.
  Clock clock() const {
    return [ns = ns_] { return TimePoint(std::chrono::nanoseconds(ns->load())); };
  }

 private:
  std::shared_ptr<std::atomic<int64_t>> ns_;
};

}  // namespace msk::timing
