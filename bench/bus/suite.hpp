#pragma once
/// \file The whole bus benchmark: ddsperf reference, round trips and throughput for every
/// vendor pair, each result printed as one JSON line.
#include "ddsperf.hpp"
#include "rtt.hpp"
#include "throughput.hpp"

#include <bus/vendor.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace bench {

/// Everything the suite runs.
struct SuiteConfig {
  std::string deploy_dir;
  uint32_t domain = 0;                ///< bus domain; ddsperf uses domain + 1 ... domain + 4
  std::vector<bus::Vendor> vendors;   ///< every ordered pair of these is measured
  bool run_rtt = true;
  bool run_throughput = true;
  bool run_ddsperf = true;
  bool ddsperf_all_sizes = true;      ///< also run ddsperf for the sizes above the smallest
  bool ddsperf_waitset = true;        ///< also run ddsperf in waitset mode for the smallest size
  bool malloc_retain = false;         ///< retain_freed_memory() is in effect (noted in the lines)
  /// Also measure every pair secured (the lines say "security":"secured", the others "plain").
  bool secure = false;
  /// ddsperf's round trips and ours, one after the other, this many times (the lines say which
  /// "round"); then per pair and size the spread of the median's ratio to ddsperf's over the
  /// rounds. The throughput runs once.
  int rounds = 1;
  RttOptions rtt;
  ThroughputOptions throughput;
  DdsperfOptions ddsperf;
};

/// Runs the suite, printing JSON lines on stdout. Returns 0 when every part ran, 1 when
/// any failed (the others still run; failures are logged on stderr).
int run_suite(const SuiteConfig& config);

/// Makes glibc keep freed memory mapped in this process (high trim threshold, large blocks
/// from the heap) and, through MALLOC_* environment variables, in the children started after.
void retain_freed_memory();

/// The default base domain of this process: 200 + 5 * (pid mod 6), so concurrent runs
/// rarely meet and the tests' domains (100..199) are never used.
uint32_t default_domain();

}  // namespace bench
