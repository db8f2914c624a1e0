#pragma once
/// \file Draining a frame reader without starving the rest of a node's loop.
#include <chrono>

namespace msk::runtime {

/// The nodes' budget per spin: long enough to batch a burst, short enough that status, the
/// model and failover keep flowing under a lossless backlog.
inline constexpr std::chrono::milliseconds kFrameDrainBudget{200};

/// Takes the samples waiting in `reader` (anything with try_take() returning an optional
/// sample with `.data`) and hands each to `process`, until none waits or `budget` has passed.
/// A lossless stream into a slow stage always has a backlog: without the budget the loop that
/// drains it would never get back to its status, its model or its failover. Returns the
/// samples taken.
template <class Reader, class Process>
int drain_within(Reader& reader, Process&& process, std::chrono::milliseconds budget = kFrameDrainBudget) {
  const auto until = std::chrono::steady_clock::now() + budget;
  int n = 0;
  while (std::chrono::steady_clock::now() < until) {
    auto s = reader.try_take();
    if (!s) break;
    process(std::move(s->data));
    ++n;
  }
  return n;
}

}  // namespace msk::runtime
