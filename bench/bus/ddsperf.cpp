#include "ddsperf.hpp"

#include "common.hpp"
#include "stats.hpp"

#include <process/child_process.hpp>

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace bench {
namespace {

using msk::process::ChildProcess;
using msk::process::ChildSpec;
using msk::process::ChildStdout;

/// Parses "12.345us" (or "ms"/"s"/"ns") into microseconds; nullopt when malformed.
std::optional<double> parse_duration_us(const std::string& token) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(token, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  const std::string unit = token.substr(used);
  if (unit == "us") return v;
  if (unit == "ms") return v * 1e3;
  if (unit == "s") return v * 1e6;
  if (unit == "ns") return v * 1e-3;
  return std::nullopt;
}

/// Parses one line of ddsperf output into an interval; nullopt for other lines.
std::optional<DdsperfInterval> parse_line(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> tok;
  for (std::string t; in >> t;) tok.push_back(t);
  // "[pid] T peer size S mean Xus min Xus 50% Xus 90% Xus 99% Xus max Xus cnt N"
  if (tok.size() < 5 || tok[0].empty() || tok[0][0] != '[') return std::nullopt;
  DdsperfInterval iv;
  bool has_size = false, has_median = false, has_p99 = false, has_count = false;
  try {
    iv.time_s = std::stod(tok[1]);
    for (size_t i = 2; i + 1 < tok.size(); ++i) {
      const std::string& key = tok[i];
      const std::string& val = tok[i + 1];
      if (key == "size") {
        iv.size = std::stoul(val);
        has_size = true;
      } else if (key == "50%") {
        auto us = parse_duration_us(val);
        has_median = us.has_value();
        iv.half_median_us = us.value_or(0);
      } else if (key == "99%") {
        auto us = parse_duration_us(val);
        has_p99 = us.has_value();
        iv.half_p99_us = us.value_or(0);
      } else if (key == "cnt") {
        iv.count = std::stoll(val);
        has_count = true;
      }
    }
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (!(has_size && has_median && has_p99 && has_count) || iv.count <= 0) return std::nullopt;
  return iv;
}

}  // namespace

std::string cyclone_uri(const std::string& deploy_dir) {
  // The same tuning the bus's Cyclone backend puts before the config file, so both
  // sides run on equal terms.
  return std::string(bus::cyclone_interop_tuning_xml()) + ",file://" + loopback_config(deploy_dir, bus::Vendor::cyclone);
}

std::vector<DdsperfInterval> parse_ddsperf_output(const std::string& text) {
  std::vector<DdsperfInterval> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (auto iv = parse_line(line)) out.push_back(*iv);
  return out;
}

std::optional<DdsperfRtt> aggregate_ddsperf(const std::vector<DdsperfInterval>& intervals) {
  if (intervals.empty()) return std::nullopt;
  // ddsperf may print a line per peer name within one interval (a GUID before the name is
  // known); the first reported time is the discovery/warm-up interval and is dropped.
  const double first_time = intervals.front().time_s;
  std::vector<double> medians, p99s;
  DdsperfRtt r;
  for (const auto& iv : intervals) {
    if (iv.time_s == first_time && intervals.back().time_s != first_time) continue;
    medians.push_back(iv.half_median_us);
    p99s.push_back(iv.half_p99_us);
    r.count += iv.count;
    ++r.intervals;
  }
  r.median_us = 2.0 * median(medians);  // ddsperf prints half the round trip
  r.p99_us = 2.0 * median(p99s);
  return r;
}

std::optional<DdsperfRtt> run_ddsperf_rtt(const DdsperfOptions& o, size_t size_bytes, const std::string& mode) {
  const std::vector<std::string> env{"CYCLONEDDS_URI=" + cyclone_uri(o.deploy_dir)};
  const std::string domain = std::to_string(o.domain);
  std::string text;
  std::optional<int> code;
  try {
    // The pong outlives the ping by a margin (it is terminated as soon as the ping is done).
    ChildProcess pong(ChildSpec{.program = o.program,
                                .args = {"-i", domain, "-D", std::to_string(o.seconds + 30), "pong", mode},
                                .env = env,
                                .out = o.verbose ? ChildStdout::to_stderr : ChildStdout::discard});
    ChildProcess ping(ChildSpec{.program = o.program,
                                .args = {"-i", domain, "-D", std::to_string(o.seconds), "-Qminmatch:1",
                                         "-Qinitwait:20", "ping", "size", std::to_string(size_bytes), mode},
                                .env = env,
                                .out = ChildStdout::capture});
    const auto limit = std::chrono::seconds(o.seconds + 30);
    if (!ping.read_all(text, limit)) log("ddsperf ping did not finish within %lld s", static_cast<long long>(limit.count()));
    code = ping.wait(std::chrono::seconds(5));
    if (!code) code = ping.terminate();
    pong.terminate();
  } catch (const std::exception& e) {
    log("ddsperf: %s", e.what());
    return std::nullopt;
  }
  if (o.verbose) std::fputs(text.c_str(), stderr);
  if (*code != 0) {
    log("ddsperf ping (size %zu, %s) exited with code %d", size_bytes, mode.c_str(), *code);
    return std::nullopt;
  }
  auto rtt = aggregate_ddsperf(parse_ddsperf_output(text));
  if (!rtt) log("ddsperf ping (size %zu, %s) printed no latency figures", size_bytes, mode.c_str());
  return rtt;
}

}  // namespace bench
