// msk-bench-wrapping: the wrapping service's cost (issue 6).
//   deform   per frame per muscle of the LHDL hip over hip_flexion.mot: MuscleDeformer
//            without bone impenetrability (target ≤ 5 ms) and with it (target ≤ 50 ms), with
//            CGAL's Surface_mesh_deformation (ARAP) on the same mesh and handles as the peer
//   service  the msk-wrapping node on the bus (in process, real DDS participants) fed the
//            sweep's region poses: sustained frames/s of every muscle's deformed mesh
//            (target ≥ 60 Hz on 2 cores)
//   --quick  the phantom, few frames (CI's correctness run)
// Results are JSON lines on stdout; diagnostics go to stderr.
#include "common.hpp"
#include "compute.hpp"
#include "service.hpp"

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <exception>

#ifndef MSK_BENCH_SOURCE_DIR
#define MSK_BENCH_SOURCE_DIR "."
#endif

namespace {

template <typename F>
void guarded(const char* what, bool& ok, F&& part) {
  try {
    part();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-bench-wrapping: %s failed: %s\n", what, e.what());
    ok = false;
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path repo = MSK_BENCH_SOURCE_DIR;
  CLI::App app{"msk-bench-wrapping: deformation per frame and the wrapping service's sustained rate"};
  bool quick = false, no_peer = false, no_deform = false, no_service = false;
  std::string data_root = bench::default_data_root(repo).string();
  int domain = -1;
  bench::DeformBenchOptions deform;
  bench::ServiceBenchOptions so;
  std::vector<std::string> vendors{"cyclonedds", "fastdds"};
  app.add_flag("--quick", quick, "the phantom, few frames");
  app.add_option("--data-root", data_root, "the shared data folder")->capture_default_str();
  app.add_option("--stride", deform.frame_stride, "use every n-th frame of the sweep for the per-frame timings")
      ->capture_default_str();
  app.add_option("--repeat", deform.repeat, "passes over the sweep for the per-frame timings")->capture_default_str();
  app.add_option("--muscle", deform.muscle, "time only this muscle's deformation");
  std::string mode = "both";
  app.add_option("--mode", mode, "the deformation timed: plain, impenetrable or both")
      ->check(CLI::IsMember({"plain", "impenetrable", "both"}))
      ->capture_default_str();
  app.add_flag("--no-peer", no_peer, "skip CGAL's ARAP");
  app.add_flag("--no-deform", no_deform, "skip the per-frame timings");
  app.add_flag("--no-service", no_service, "skip the service on the bus");
  app.add_option("--service-frames", so.frames, "region-pose frames sent to the service")->capture_default_str();
  app.add_option("--vendor", vendors, "bus vendors for the service run")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain (default: 200 + pid % 30)");
  CLI11_PARSE(app, argc, argv);
  try {
    bool ok = true;
    const bench::Sweep sweep = quick ? bench::phantom_sweep(24) : bench::lhdl_sweep(data_root, repo);
    so.domain = domain >= 0 ? domain : 200 + static_cast<int>(getpid() % 30);
    if (quick && app.count("--service-frames") == 0) so.frames = 60;
    if (!no_deform) guarded("deformation", ok, [&] { 
      deform.peer = !no_peer && mode != "impenetrable";
      deform.plain = mode != "impenetrable";
      deform.impenetrable = mode != "plain";
      bench::run_deformation_bench(sweep, deform);
     });
    if (!no_service)
      for (const auto& v : vendors)
        for (const bool impenetrable : {false, true}) {
          so.vendor = v;
          so.impenetrable = impenetrable;
          guarded("service", ok, [&] { bench::run_service_bench(sweep, so); });
        }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-bench-wrapping: %s\n", e.what());
    return 1;
  }
}
