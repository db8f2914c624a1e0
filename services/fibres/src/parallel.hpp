#pragma once
// Two-way parallelism inside one decomposition (private to the library).
#include <future>
#include <thread>
#include <utility>

namespace msk::fibres::detail {

/// Runs `f(0, n / 2)` and `f(n / 2, n)`, the first on a second thread when the machine has more
/// than one core. The split does not depend on the core count, so a computation whose parts
/// depend on their range (which neighbours a half sees) gives the same result everywhere.
/// An exception from either half propagates once both have finished (the second half's when
/// both throw).
template <class F>
void in_two_halves(int n, F&& f) {
  if (std::thread::hardware_concurrency() < 2 || n < 2) {
    f(0, n / 2);
    f(n / 2, n);
    return;
  }
  auto first = std::async(std::launch::async, [&] { f(0, n / 2); });
  try {
    f(n / 2, n);
  } catch (...) {
    first.wait();
    throw;
  }
  first.get();
}

/// Starts `f` on a second thread when the machine has more than one core, else defers it to
/// the get() of the returned future.
template <class F>
auto start_beside(F&& f) {
  return std::async(std::thread::hardware_concurrency() < 2 ? std::launch::deferred : std::launch::async,
                    std::forward<F>(f));
}

}  // namespace msk::fibres::detail
