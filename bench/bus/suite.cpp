#include "suite.hpp"

#include "json_line.hpp"
#include "stats.hpp"

#include <deploy_security/material.hpp>
#include <process/child_process.hpp>

#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <cstdlib>
#include <exception>
#include <map>
#include <optional>
#include <tuple>
#include <vector>

namespace bench {
namespace {

/// The ddsperf round trips by payload size: listener mode (ddsperf's default, the pong
/// answers on Cyclone's receive thread) for peer_value, waitset mode (an application
/// thread is woken, as with Reader::take) for peer_waitset_value.
struct PeerTable {
  std::map<size_t, DdsperfRtt> listener;
  std::map<size_t, DdsperfRtt> waitset;
};

/// The median or p99 of the ddsperf run of `size` in `table`, if there was one.
std::optional<double> peer_stat(const std::map<size_t, DdsperfRtt>& table, size_t size, bool is_median) {
  const auto it = table.find(size);
  if (it == table.end()) return std::nullopt;
  return is_median ? it->second.median_us : it->second.p99_us;
}

/// value / peer, or nothing without a peer.
std::optional<double> ratio(double value, const std::optional<double>& peer) {
  return peer ? std::optional<double>(value / *peer) : std::nullopt;
}

/// A partition unique to this run and sub-benchmark.
std::string partition(const std::string& what, bus::Vendor w, bus::Vendor r) {
  return "msk-bench-" + std::to_string(getpid()) + "-" + what + "-" + std::string(bus::to_string(w)) + "-" +
         std::string(bus::to_string(r));
}

/// The fields every line of a vendor pair starts with; `secured`: measured with DDS Security.
JsonLine pair_line(const SuiteConfig& c, const char* metric, bus::Vendor w, bus::Vendor r, bool secured = false) {
  JsonLine j;
  j.add("bench", "bus").add("metric", metric);
  j.add("writer", bus::to_string(w)).add("reader", bus::to_string(r));
  j.add("security", secured ? "secured" : "plain");
  if (c.malloc_retain) j.add("malloc", "retain");
  return j;
}

/// Runs ddsperf for every size asked for and prints its lines; fills `peers`.
/// Returns false when ddsperf exists but failed.
bool ddsperf_part(const SuiteConfig& c, PeerTable& peers) {
  if (!msk::process::find_program(c.ddsperf.program)) {
    log("'%s' not found (install cyclonedds-tools): no ddsperf reference in this run", c.ddsperf.program.c_str());
    return true;
  }
  std::vector<std::pair<size_t, std::string>> runs;
  const size_t smallest = *std::min_element(c.rtt.sizes.begin(), c.rtt.sizes.end());
  for (size_t s : c.rtt.sizes)
    if (s == smallest || c.ddsperf_all_sizes) runs.emplace_back(s, "listener");
  if (c.ddsperf_waitset) runs.emplace_back(smallest, "waitset");
  bool ok = true;
  uint32_t domain = c.domain + 1;
  for (const auto& [size, mode] : runs) {
    DdsperfOptions o = c.ddsperf;
    o.domain = domain++;  // a fresh domain per run: no stale ddsperf peer can count as a match
    o.deploy_dir = c.deploy_dir;
    log("ddsperf ping/pong, %zu B, %s mode, %d s", size, mode.c_str(), o.seconds);
    const auto rtt = run_ddsperf_rtt(o, size, mode);
    if (!rtt) {
      ok = false;
      continue;
    }
    (mode == "listener" ? peers.listener : peers.waitset)[size] = *rtt;
    for (const char* stat : {"median", "p99"}) {
      const double v = std::string(stat) == "median" ? rtt->median_us : rtt->p99_us;
      JsonLine j = pair_line(c, "ddsperf_rtt_us", bus::Vendor::cyclone, bus::Vendor::cyclone);
      j.add("stat", stat).add("size_bytes", static_cast<uint64_t>(size)).add("value", v).add("unit", "us");
      j.add("mode", mode).add("roundtrips", rtt->count).add("intervals", rtt->intervals);
      j.add("half_rtt_us", v / 2.0);
      j.add("note", "ddsperf prints half the round trip; value is twice its figure (median over 1 s intervals)");
      j.emit();
    }
  }
  return ok;
}

/// The identity folder of `vendor`'s side under the run's security folder (empty: plain).
std::string identity(const std::string& security, bus::Vendor vendor) {
  return security.empty() ? std::string() : security + "/bench-" + std::string(bus::to_string(vendor));
}

/// The security material of a secured run in `dir`: one identity per vendor that may publish
/// and subscribe every bench/ topic, under the product's governance (their data encrypted, as
/// the patient topics' are).
void make_security(const SuiteConfig& c, const std::string& dir) {
  namespace ds = msk::deploy_security;
  const msk::deploy::Deployment d{.name = "bench", .domain = c.domain};
  ds::create(d, dir, {}, true);
  for (const char* v : {"cyclone", "fastdds"}) ds::issue(d, dir, {std::string("bench-") + v, v, {{"bench/*"}, {"bench/*"}}});
}

/// Per requested size: our median round trip over ddsperf's, for the rounds' spread.
using Ratios = std::map<size_t, double>;

/// Round trips of one vendor pair; prints median and p99 per size and returns the medians'
/// ratios to ddsperf's. `security`: the run's security folder (empty: plain); `round`: 1-based,
/// printed when the suite has more than one.
Ratios rtt_pair(const SuiteConfig& c, bus::Vendor w, bus::Vendor r, const PeerTable& peers,
                const std::string& security, int round) {
  Ratios ratios;
  const std::string part = partition(security.empty() ? "rtt" : "rtt-secured", w, r);
  const Endpoint ping{w, c.domain, part, c.deploy_dir, identity(security, w)};
  const Endpoint pong{r, c.domain, part, c.deploy_dir, identity(security, r)};
  log("round trips %s -> %s%s", std::string(bus::to_string(w)).c_str(), std::string(bus::to_string(r)).c_str(),
      security.empty() ? "" : ", secured");
  for (const RttResult& res : run_rtt_pair(ping, pong, c.rtt)) {
    for (const bool is_median : {true, false}) {
      const double v = is_median ? median(res.rtt_us) : quantile(res.rtt_us, 0.99);
      JsonLine j = pair_line(c, "bus_rtt_us", w, r, !security.empty());
      j.add("stat", is_median ? "median" : "p99").add("size_bytes", static_cast<uint64_t>(res.size_bytes));
      j.add("value", v).add("unit", "us");
      j.add("samples", static_cast<uint64_t>(res.rtt_us.size())).add("retries", res.retries);
      if (c.rounds > 1) j.add("round", static_cast<uint64_t>(round));
      const auto pv = peer_stat(peers.listener, res.requested_bytes, is_median);
      j.add("peer", "ddsperf").add("peer_value", pv).add("ratio", ratio(v, pv));
      if (is_median && pv) ratios[res.requested_bytes] = v / *pv;
      if (const auto wv = peer_stat(peers.waitset, res.requested_bytes, is_median))
        j.add("peer_waitset_value", wv).add("ratio_waitset", ratio(v, wv));
      j.emit();
    }
  }
  return ratios;
}

/// Per pair and size, the median, least and greatest of the rounds' ratios.
void emit_ratio_spread(const SuiteConfig& c, bus::Vendor w, bus::Vendor r, bool secured,
                       const std::vector<Ratios>& rounds) {
  std::map<size_t, std::vector<double>> by_size;
  for (const Ratios& round : rounds)
    for (const auto& [size, q] : round) by_size[size].push_back(q);
  for (const auto& [size, qs] : by_size) {
    JsonLine j = pair_line(c, "bus_rtt_ratio", w, r, secured);
    j.add("stat", "median over rounds").add("size_bytes", static_cast<uint64_t>(size));
    j.add("value", median(qs)).add("unit", "ratio");
    j.add("min", *std::min_element(qs.begin(), qs.end())).add("max", *std::max_element(qs.begin(), qs.end()));
    j.add("rounds", static_cast<uint64_t>(qs.size())).add("peer", "ddsperf");
    j.add("note", "each round: ddsperf, then our round trips; the ratio of the two medians of the same round");
    j.emit();
  }
}

/// Throughput of one vendor pair; prints one line. `security` as for rtt_pair.
void throughput_pair(const SuiteConfig& c, bus::Vendor w, bus::Vendor r, const std::string& security) {
  const std::string part = partition(security.empty() ? "tp" : "tp-secured", w, r);
  const Endpoint source{w, c.domain, part, c.deploy_dir, identity(security, w)};
  const Endpoint sink{r, c.domain, part, c.deploy_dir, identity(security, r)};
  log("throughput %s -> %s%s", std::string(bus::to_string(w)).c_str(), std::string(bus::to_string(r)).c_str(),
      security.empty() ? "" : ", secured");
  const ThroughputResult res = run_throughput_pair(source, sink, c.throughput);
  JsonLine j = pair_line(c, "bus_throughput", w, r, !security.empty());
  j.add("size_bytes", static_cast<uint64_t>(res.size_bytes)).add("vertices", static_cast<uint64_t>(c.throughput.vertices));
  j.add("value", res.samples_per_s).add("unit", "samples/s").add("lost", res.lost);
  j.add("received", res.received).add("sent", static_cast<int64_t>(c.throughput.count));
  j.add("mb_per_s", res.samples_per_s * static_cast<double>(res.size_bytes) / 1e6);
  j.add("seconds", res.seconds);
  j.add("qos", c.throughput.depth > 0 ? "reliable, volatile, keep-last " + std::to_string(c.throughput.depth)
                                      : std::string("reliable, volatile, keep-all"));
  j.emit();
}

/// Runs `part`, logging and recording a failure instead of propagating it.
template <class F>
void guarded(const char* what, bool& ok, F&& part) {
  try {
    part();
  } catch (const std::exception& e) {
    log("%s failed: %s", what, e.what());
    ok = false;
  }
}

}  // namespace

void retain_freed_memory() {
  constexpr int kTrim = 1 << 30;   // never give freed heap memory back
  constexpr int kMmap = 32 << 20;  // glibc's maximum: blocks up to 32 MB come from the heap
  mallopt(M_TRIM_THRESHOLD, kTrim);
  mallopt(M_MMAP_THRESHOLD, kMmap);
  setenv("MALLOC_TRIM_THRESHOLD_", std::to_string(kTrim).c_str(), 1);
  setenv("MALLOC_MMAP_THRESHOLD_", std::to_string(kMmap).c_str(), 1);
}

uint32_t default_domain() { return 200 + 5 * (static_cast<uint32_t>(getpid()) % 6); }

int run_suite(const SuiteConfig& c) {
  bool ok = true;
  std::vector<std::string> modes{""};  // plain, then (--secure) secured with the material made here
  const std::string dir = (std::filesystem::temp_directory_path() / ("msk-bench-security-" + std::to_string(getpid()))).string();
  if (c.secure) {
    guarded("security material", ok, [&] { make_security(c, dir); });
    modes.push_back(dir);
  }
  std::map<std::tuple<bus::Vendor, bus::Vendor, std::string>, std::vector<Ratios>> ratios;
  for (int round = 1; round <= std::max(c.rounds, 1); ++round) {
    PeerTable peers;
    if (c.run_ddsperf && !c.rtt.sizes.empty() && !ddsperf_part(c, peers)) ok = false;
    // Each pair plain and secured one after the other, so both meet the same machine load.
    for (bus::Vendor w : c.vendors)
      for (bus::Vendor r : c.vendors)
        for (const auto& security : modes) {
          if (c.run_rtt && !c.rtt.sizes.empty())
            guarded("round trips", ok, [&] { ratios[{w, r, security}].push_back(rtt_pair(c, w, r, peers, security, round)); });
          if (c.run_throughput && round == 1) guarded("throughput", ok, [&] { throughput_pair(c, w, r, security); });
        }
  }
  if (c.rounds > 1)
    for (const auto& [pair, rounds] : ratios)
      emit_ratio_spread(c, std::get<0>(pair), std::get<1>(pair), !std::get<2>(pair).empty(), rounds);
  if (c.secure) std::filesystem::remove_all(dir);
  return ok ? 0 : 1;
}

}  // namespace bench
