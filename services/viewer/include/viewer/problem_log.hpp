#pragma once
/// \file Bad input the bridge ignored, for its log: every problem is counted by kind, and its
/// message kept for printing, at most `burst` lines of a kind per second so that a stream of
/// bad samples cannot flood the log. Thread-safe.
#include <timing/clock.hpp>

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace msk::viewer {

class ProblemLog {
 public:
  /// `burst`: lines of one kind kept per second (the rest are only counted). The windows are
  /// timed by `clock` (empty: the steady clock).
  explicit ProblemLog(size_t burst = 5, timing::Clock clock = {})
      : burst_(burst), clock_(timing::or_steady(std::move(clock))) {}

  /// Counts a problem of `kind` and keeps `message` unless the kind's burst is spent.
  void report(const std::string& kind, const std::string& message);
  /// The lines kept since the previous call, oldest first; for a kind whose burst was spent,
  /// once its one-second window is over, a line saying how many were only counted.
  std::vector<std::string> take();
  /// Problems of each kind so far.
  std::map<std::string, uint64_t> counts() const;
  /// The newest message; empty when none.
  std::string last() const;

 private:
  struct Kind {
    uint64_t count = 0;
    uint64_t unlogged = 0;  ///< counted but not kept since the last take()
    size_t in_window = 0;
    std::chrono::steady_clock::time_point window{};
  };
  mutable std::mutex mutex_;
  size_t burst_;
  timing::Clock clock_;
  std::map<std::string, Kind> kinds_;
  std::deque<std::string> lines_;
  std::string last_;
};

}  // namespace msk::viewer
