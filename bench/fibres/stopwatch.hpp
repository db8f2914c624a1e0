#pragma once
/// \file Wall time of one call, and a sink that keeps the optimiser from dropping results.
#include <chrono>

namespace bench {

/// Runs `f` once and returns its wall time in milliseconds (steady clock).
template <class F>
double elapsed_ms(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

/// Adds `value` to a process-wide volatile accumulator, so timed work that only produces
/// `value` cannot be optimised away.
inline void keep(double value) {
  static volatile double sink = 0;
  sink = sink + value;
}

}  // namespace bench
