// msk-bench-fusion: the fusion service's per-frame cost and its rate on the bus (issue 5).
//   compute  median µs per frame of FrameRegistrar::solve on the LHDL hip scaled to the
//            walking_1.c3d subject (thigh cluster calibrated),
//            gait2392 (subject01_walk1.trc), the phantom and the phantom with a swapped
//            marker; of FusionEngine::process on LHDL and gait2392; of MotionRetargeter::step
//            on the gait phantom
//   bus      motion source -> FusionNode (child process) -> region-pose sink on loopback, per
//            vendor pair: latency from the source stamp (median, p99) and frames/s sustained
//   --quick  the phantom only, few frames, same-vendor pairs (CI's correctness run)
// Results are JSON lines on stdout; diagnostics go to stderr. The node role is this binary
// re-executed (`msk-bench-fusion node ...`).
#include "common.hpp"
#include "compute.hpp"
#include "pipeline.hpp"

#include <bus/errors.hpp>

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>

#ifndef MSK_BENCH_SOURCE_DIR
#define MSK_BENCH_SOURCE_DIR "."
#endif

namespace {

/// Runs `part`, logging a failure (and recording it) instead of propagating it.
template <class F>
void guarded(const char* what, bool& ok, F&& part) {
  try {
    part();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-bench-fusion: %s failed: %s\n", what, e.what());
    ok = false;
  }
}

/// The vendor pairs to measure: every ordered pair of `vendors`, or only same-vendor pairs.
std::vector<std::pair<bus::Vendor, bus::Vendor>> vendor_pairs(const std::vector<std::string>& names, bool same_only) {
  std::vector<bus::Vendor> vs;
  if (names.empty()) vs = bus::available_vendors();
  for (const auto& n : names) {
    const bus::Vendor v = bus::parse_vendor(n);
    if (!bus::vendor_available(v)) throw bus::ConfigError("vendor '" + n + "' is not built into this binary");
    vs.push_back(v);
  }
  std::vector<std::pair<bus::Vendor, bus::Vendor>> out;
  for (const auto w : vs)
    for (const auto r : vs)
      if (!same_only || w == r) out.emplace_back(w, r);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Benchmarks the fusion service: per-frame registration, engine and retargeting time, and frames/s "
      "and latency through the bus. Prints one JSON object per line."};
  const std::filesystem::path repo = MSK_BENCH_SOURCE_DIR;
  bench::PipelineOptions po{.deploy_dir = (repo / "deploy").string()};
  bench::ComputeOptions co;
  bool quick = false, no_compute = false, no_bus = false, same_vendor_only = false;
  int domain = -1;
  std::vector<std::string> vendors;
  std::string data_root = bench::default_data_root(repo).string();
  app.add_flag("--quick", quick, "the phantom only, few frames, same-vendor pairs (CI: checks the bench works)");
  app.add_option("--data-root", data_root, "shared data (default: $MSK_DATA_ROOT, else ../shared/data)")
      ->capture_default_str();
  app.add_option("--deploy-dir", po.deploy_dir, "directory with the loopback configs")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain (default: 200-229 by pid)")->check(CLI::Range(0, 230));
  app.add_option("--vendors", vendors, "vendors whose ordered pairs are measured (default: all built in)")
      ->delimiter(',');
  app.add_flag("--same-vendor-only", same_vendor_only, "only cyclone->cyclone, fastdds->fastdds");
  app.add_option("--frames", co.min_frames, "timed frames per compute figure (at least)")->capture_default_str();
  app.add_option("--bus-model", po.model,
                 "model streamed through the bus: lhdl, gait2392 (solved with its OpenSim IK setup) or phantom")
      ->capture_default_str();
  app.add_option("--bus-solver", po.solver, "how the bus pipeline's fusion solves frames without an IK setup")
      ->check(CLI::IsMember({"auto", "ik", "registration"}))
      ->capture_default_str();
  app.add_option("--bus-frames", po.throughput_frames, "frames sent as fast as possible")->capture_default_str();
  app.add_option("--latency-frames", po.latency_frames, "frames sent paced for the latency")->capture_default_str();
  app.add_option("--latency-rate", po.latency_rate_hz, "rate of the paced frames (Hz)")->capture_default_str();
  app.add_flag("--no-compute", no_compute, "skip the in-process timings");
  app.add_flag("--no-bus", no_bus, "skip the bus pipeline");

  bench::Endpoint node_ep;
  std::string node_vendor;
  bench::NodeRoleOptions role;
  int lifetime_s = 600;
  CLI::App* node = app.add_subcommand("node", "(internal) the FusionNode of the bus pipeline");
  node->add_option("--vendor", node_vendor)->required();
  node->add_option("--domain", node_ep.domain)->required();
  node->add_option("--partition", node_ep.partition)->required();
  node->add_option("--deploy-dir", node_ep.deploy_dir)->required();
  node->add_option("--mapping", role.mapping, "marker,landmark CSV for markers named differently");
  node->add_option("--cluster", role.clusters,
                   "REGION=M1,M2,...: technical cluster calibrated from the first 20 frames");
  node->add_option("--ik-setup", role.ik_setup, "OpenSim IK setup to solve with");
  node->add_option("--solver", role.solver, "without --ik-setup: auto, ik or registration");
  node->add_option("--lifetime", lifetime_s, "exit after this many seconds at the latest");
  CLI11_PARSE(app, argc, argv);

  try {
    if (node->parsed()) {
      bench::block_stop_signals();  // before any DDS thread exists, so all inherit the mask
      node_ep.vendor = bus::parse_vendor(node_vendor);
      return bench::run_node_role(node_ep, role, std::chrono::seconds(lifetime_s));
    }
    const std::filesystem::path data = data_root;
    po.domain = domain >= 0 ? static_cast<uint32_t>(domain) : 200 + static_cast<uint32_t>(getpid()) % 30;
    if (quick) {
      auto unless_given = [&](const char* option, auto& field, auto value) {
        if (app.count(option) == 0) field = value;
      };
      unless_given("--frames", co.min_frames, 500);
      co.warmup_frames = 20;
      unless_given("--bus-model", po.model, std::string("phantom"));
      unless_given("--bus-frames", po.throughput_frames, 500);
      unless_given("--latency-frames", po.latency_frames, 50);
      same_vendor_only = true;
    }
    bool ok = true;
    std::optional<bench::FusionCase> lhdl;  // scaled once, for the compute and the bus parts
    auto lhdl_case = [&]() -> const bench::FusionCase& {
      if (!lhdl) lhdl = bench::lhdl_case(data, repo);
      return *lhdl;
    };
    if (!no_compute) {
      if (!quick) {
        guarded("lhdl_hip", ok, [&] {
          bench::bench_registration(lhdl_case(), co);
          bench::bench_engine(lhdl_case(), co);
          bench::bench_engine(lhdl_case(), co, msk::fusion::FusionSolver::registration);
        });
        guarded("gait2392", ok, [&] {
          const auto c = bench::gait2392_case(data);
          bench::bench_registration(c, co);
          bench::bench_engine(c, co);
          bench::bench_engine(c, co, msk::fusion::FusionSolver::registration);
          bench::bench_inverse_kinematics(data, co);
        });
      }
      guarded("phantom", ok, [&] {
        const auto c = bench::phantom_case(240, false);
        bench::bench_registration(c, co);
        if (quick) bench::bench_engine(c, co);
      });
      guarded("phantom_swapped", ok, [&] { bench::bench_registration(bench::phantom_case(240, true), co); });
      guarded("retargeting", ok, [&] { bench::bench_retargeting(co, 300, 0.8); });
    }
    if (!no_bus) {
      if (po.model != "lhdl" && po.model != "phantom" && po.model != "gait2392")
        throw std::invalid_argument("--bus-model must be lhdl, gait2392 or phantom, not '" + po.model + "'");
      std::optional<bench::FusionCase> other;
      if (po.model == "phantom") other = bench::phantom_case(240, false);
      if (po.model == "gait2392") other = bench::gait2392_case(data);
      for (const auto& [w, r] : vendor_pairs(vendors, same_vendor_only)) {
        std::fprintf(stderr, "msk-bench-fusion: bus pipeline %s -> %s\n", std::string(bus::to_string(w)).c_str(),
                     std::string(bus::to_string(r)).c_str());
        guarded("bus pipeline", ok, [&] { bench::run_pipeline_pair(po, other ? *other : lhdl_case(), w, r); });
      }
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-bench-fusion: %s\n", e.what());
    return 1;
  }
}
