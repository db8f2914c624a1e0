// msk-bench-bus: round-trip latency (64 B / 64 KB / 4 MB) and 540 KB throughput of the bus
// for every vendor pair, next to Cyclone's ddsperf measured in the same run. Results are
// JSON lines on stdout; diagnostics go to stderr. The pong and source roles are this same
// binary re-executed as a child process (`msk-bench-bus pong ...`, `msk-bench-bus source ...`).
#include "common.hpp"
#include "suite.hpp"

#include <bus/errors.hpp>
#include <bus/vendor.hpp>

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <exception>

#ifndef MSK_BENCH_DEPLOY_DIR
#define MSK_BENCH_DEPLOY_DIR "deploy"
#endif

namespace {

/// Options shared by the child roles: where their participant lives and how long they may live.
struct ChildOptions {
  std::string vendor = "cyclone";
  bench::Endpoint endpoint;
  int lifetime_s = 600;
};

/// Adds the endpoint options of a child role to `cmd`.
void add_child_options(CLI::App* cmd, ChildOptions& o) {
  cmd->add_option("--vendor", o.vendor, "cyclone or fastdds")->required();
  cmd->add_option("--domain", o.endpoint.domain, "DDS domain id")->required();
  cmd->add_option("--partition", o.endpoint.partition, "DDS partition")->required();
  cmd->add_option("--deploy-dir", o.endpoint.deploy_dir, "directory with the loopback configs")->required();
  cmd->add_option("--lifetime", o.lifetime_s, "exit after this many seconds at the latest");
  cmd->add_option("--security", o.endpoint.security, "DDS Security identity folder (empty: plain)");
}

/// Applies --quick: tiny counts, one size, short ddsperf run; for CI, a few seconds in all.
/// Options given explicitly on the command line keep their values.
void make_quick(bench::SuiteConfig& c, const CLI::App& app) {
  auto unless_given = [&](const char* option, auto& field, auto value) {
    if (app.count(option) == 0) field = value;
  };
  unless_given("--sizes", c.rtt.sizes, std::vector<size_t>{64});
  unless_given("--samples", c.rtt.samples, 50);
  unless_given("--warmup", c.rtt.warmup, 10);
  unless_given("--tp-count", c.throughput.count, 20);
  unless_given("--tp-warmup", c.throughput.warmup, 5);
  unless_given("--ddsperf-seconds", c.ddsperf.seconds, 2);
  c.ddsperf_waitset = false;
}

/// Parses the comma-separated vendor list; empty means every vendor built in.
std::vector<bus::Vendor> parse_vendors(const std::vector<std::string>& names) {
  if (names.empty()) return bus::available_vendors();
  std::vector<bus::Vendor> out;
  for (const auto& n : names) {
    const bus::Vendor v = bus::parse_vendor(n);
    if (!bus::vendor_available(v)) throw bus::ConfigError("vendor '" + n + "' is not built into this binary");
    out.push_back(v);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Benchmarks the msk bus: round-trip latency and throughput across DDS vendors, with ddsperf as "
               "the reference. Prints one JSON object per line."};
  bench::SuiteConfig c;
  c.deploy_dir = MSK_BENCH_DEPLOY_DIR;
  c.rtt.sizes = {64, 64 * 1024, 4 * 1024 * 1024};
  bool quick = false, no_rtt = false, no_tp = false, no_ddsperf = false, ddsperf_small_only = false;
  int domain = -1;
  std::vector<std::string> vendors;
  app.add_flag("--quick", quick, "tiny sample counts and one size (CI: checks the bench works)");
  app.add_option("--deploy-dir", c.deploy_dir, "directory with cyclonedds/loopback.xml and fastdds/loopback.xml")
      ->capture_default_str();
  app.add_option("--domain", domain, "base DDS domain id: the bus uses it, ddsperf the next four (default: 200-225 "
                                     "by pid)")->check(CLI::Range(0, 228));
  app.add_option("--vendors", vendors, "vendors whose every ordered pair is measured (default: all built in)")
      ->delimiter(',');
  app.add_option("--sizes", c.rtt.sizes, "round-trip payload sizes in bytes")->delimiter(',')->capture_default_str();
  app.add_option("--samples", c.rtt.samples, "timed round trips per size below 1 MB")->capture_default_str();
  app.add_option("--large-samples", c.rtt.large_samples, "timed round trips per size of 1 MB or more")
      ->capture_default_str();
  app.add_option("--warmup", c.rtt.warmup, "untimed round trips before the timed ones")->capture_default_str();
  bool session_per_size = false;
  app.add_flag("--session-per-size", session_per_size,
               "a fresh pong process and ping participant per round-trip size (default: one for all sizes)");
  app.add_option("--tp-count", c.throughput.count, "timed samples of the throughput run")->capture_default_str();
  app.add_option("--tp-warmup", c.throughput.warmup, "untimed samples before them")->capture_default_str();
  app.add_option("--tp-vertices", c.throughput.vertices, "vertices per mesh (3 floats each)")->capture_default_str();
  app.add_option("--tp-depth", c.throughput.depth, "keep-last depth of the stream (0: keep-all)")->capture_default_str();
  app.add_option("--tp-rate", c.throughput.rate_hz, "offered rate in samples/s (0: as fast as possible)")
      ->capture_default_str();
  app.add_option("--ddsperf", c.ddsperf.program, "the ddsperf executable")->capture_default_str();
  app.add_option("--ddsperf-seconds", c.ddsperf.seconds, "duration of each ddsperf run")->capture_default_str();
  app.add_flag("--ddsperf-small-only", ddsperf_small_only, "run ddsperf for the smallest size only");
  app.add_option("--rounds", c.rounds,
                 "ddsperf's round trips and ours this many times, alternating, with the spread of the ratio")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--no-rtt", no_rtt, "skip the round trips");
  app.add_flag("--no-throughput", no_tp, "skip the throughput runs");
  app.add_flag("--no-ddsperf", no_ddsperf, "skip the ddsperf reference");
  app.add_flag("--secure", c.secure,
               "also measure every pair with DDS Security (builtin plugins, the patient topics' ENCRYPT "
               "protection), next to the plain figures of the same run");
  app.add_flag("--malloc-retain", c.malloc_retain,
               "keep freed heap memory mapped (glibc trim/mmap thresholds), here and in the children: shows "
               "what page faults on fresh large sample buffers cost");
  app.add_flag("-v,--verbose", c.ddsperf.verbose, "copy ddsperf's output to stderr");

  ChildOptions pong_opts, source_opts;
  CLI::App* pong = app.add_subcommand("pong", "(internal) echo ping samples: the far side of the round trips");
  add_child_options(pong, pong_opts);
  std::vector<size_t> pong_sizes;
  pong->add_option("--sizes", pong_sizes, "payload sizes to echo")->delimiter(',')->required();
  CLI::App* source = app.add_subcommand("source", "(internal) write meshes: the far side of the throughput runs");
  add_child_options(source, source_opts);
  bench::ThroughputOptions tp;
  source->add_option("--vertices", tp.vertices)->required();
  source->add_option("--count", tp.count)->required();
  source->add_option("--warmup", tp.warmup)->required();
  source->add_option("--depth", tp.depth)->required();
  source->add_option("--rate", tp.rate_hz);
  CLI11_PARSE(app, argc, argv);

  try {
    if (pong->parsed() || source->parsed()) {
      bench::block_stop_signals();  // before any DDS thread exists, so all inherit the mask
      ChildOptions& o = pong->parsed() ? pong_opts : source_opts;
      o.endpoint.vendor = bus::parse_vendor(o.vendor);
      const auto lifetime = std::chrono::seconds(o.lifetime_s);
      return pong->parsed() ? bench::run_pong(o.endpoint, pong_sizes, lifetime) : bench::run_source(o.endpoint, tp, lifetime);
    }
    if (quick) make_quick(c, app);
    std::vector<size_t> distinct;  // each size has its own topics: a repeated size would share them
    for (size_t s : c.rtt.sizes)
      if (std::find(distinct.begin(), distinct.end(), s) == distinct.end()) distinct.push_back(s);
    c.rtt.sizes = distinct;
    c.domain = domain >= 0 ? static_cast<uint32_t>(domain) : bench::default_domain();
    c.vendors = parse_vendors(vendors);
    for (const bus::Vendor v : c.vendors)
      if (access(bench::loopback_config(c.deploy_dir, v).c_str(), R_OK) != 0)
        throw bus::ConfigError("no loopback config '" + bench::loopback_config(c.deploy_dir, v) +
                               "' (see --deploy-dir)");
    c.run_rtt = !no_rtt;
    c.run_throughput = !no_tp;
    c.run_ddsperf = !no_ddsperf;
    c.ddsperf_all_sizes = !ddsperf_small_only;
    c.rtt.shared_session = !session_per_size;
    if (c.malloc_retain) bench::retain_freed_memory();
    return bench::run_suite(c);
  } catch (const std::exception& e) {
    bench::log("%s", e.what());
    return 1;
  }
}
