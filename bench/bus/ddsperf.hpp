#pragma once
/// \file The raw reference: Cyclone DDS's own ddsperf ping/pong, run as two child processes
/// on the same loopback configuration, its output parsed.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace bench {

/// How to run ddsperf.
struct DdsperfOptions {
  std::string program = "ddsperf";
  uint32_t domain = 0;     ///< an isolated domain: ddsperf has no partition option
  std::string deploy_dir;  ///< for cyclonedds/loopback.xml
  int seconds = 4;         ///< ping duration (-D); the first 1 s interval is discarded
  bool verbose = false;    ///< copy ddsperf's output to stderr
};

/// One 1 s report line of ddsperf ping. ddsperf prints HALF the round trip.
struct DdsperfInterval {
  double time_s = 0;
  size_t size = 0;
  double half_median_us = 0;
  double half_p99_us = 0;
  int64_t count = 0;
};

/// The full round trip from a ddsperf run: ddsperf's half round trip, doubled.
struct DdsperfRtt {
  double median_us = 0;   ///< 2 x the median over the kept intervals of ddsperf's "50%"
  double p99_us = 0;      ///< 2 x the median over the kept intervals of ddsperf's "99%"
  int64_t count = 0;      ///< round trips in the kept intervals
  int intervals = 0;      ///< 1 s intervals kept
};

/// Runs `ddsperf pong` and `ddsperf ping size <size_bytes> <mode>` (mode: listener or
/// waitset) and returns the aggregate, or nullopt (with a log line) when ddsperf fails.
std::optional<DdsperfRtt> run_ddsperf_rtt(const DdsperfOptions& options, size_t size_bytes, const std::string& mode);

/// Parses the latency lines ("... size S mean ... 50% Xus 90% ... 99% Xus max ... cnt N")
/// of ddsperf ping output.
std::vector<DdsperfInterval> parse_ddsperf_output(const std::string& text);

/// Aggregates intervals (dropping the first when there are several: discovery, warm-up).
std::optional<DdsperfRtt> aggregate_ddsperf(const std::vector<DdsperfInterval>& intervals);

/// The Cyclone configuration URI the bus applies: its interop tuning, then the loopback file.
std::string cyclone_uri(const std::string& deploy_dir);

}  // namespace bench
