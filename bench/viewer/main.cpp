// msk-bench-viewer: what the viewer bridge (services/viewer) adds to the latency from a
// sample's source stamp to a browser having it, against a plain bus reader of the same
// samples (the peer), per vendor; frames of the phantom (default) or the LHDL hip atlas
// (--lhdl: 4 muscles, 100 fibres each) at --rate Hz.
//   --serve S  instead: serve the model and its synthetic frames for S seconds through a
//              bridge on --port, for a headless browser to measure the page (scripts/bench
//              viewer does); the address goes to stderr
//   --quick    100 frames, Cyclone only (CI's correctness run)
// Results are JSON lines on stdout; diagnostics go to stderr.
#include "common.hpp"
#include "latency_bench.hpp"

#include <atlas/manifest.hpp>
#include <model/phantom.hpp>

#include <CLI/CLI.hpp>

#include <unistd.h>

#ifndef MSK_BENCH_DEPLOY_DIR
#define MSK_BENCH_DEPLOY_DIR "deploy"
#endif
#ifndef MSK_BENCH_REPO_DIR
#define MSK_BENCH_REPO_DIR "."
#endif

int main(int argc, char** argv) {
  CLI::App app{"msk-bench-viewer: the viewer bridge's added latency, and a served scene for the page's frame rate"};
  bench::ViewerBenchConfig c{.domain = static_cast<uint32_t>(80 + getpid() % 20), .deploy_dir = MSK_BENCH_DEPLOY_DIR};
  std::string vendor = "both";
  bool quick = false, lhdl = false;
  app.add_option("--vendor", vendor, "cyclone, fastdds or both");
  app.add_option("--domain", c.domain, "DDS domain");
  app.add_option("--frames", c.frames, "frames to publish")->check(CLI::PositiveNumber);
  app.add_option("--rate", c.rate_hz, "frames per second")->check(CLI::PositiveNumber);
  app.add_option("--port", c.port, "the bridge's port (0: any free one)");
  app.add_option("--serve", c.serve_s, "serve for this many seconds instead of measuring");
  app.add_option("--web-root", c.web_root, "the page's files, served in --serve mode");
  app.add_flag("--lhdl", lhdl, "the LHDL hip atlas (needs ../shared/data or $MSK_DATA_ROOT)");
  app.add_flag("--quick", quick, "100 frames, Cyclone only");
  CLI11_PARSE(app, argc, argv);
  try {
    if (quick) {
      c.frames = 100;
      if (vendor == "both") vendor = "cyclone";
    }
    msk::model::PatientModel model;
    if (lhdl) {
      const std::filesystem::path repo = MSK_BENCH_REPO_DIR;
      model = msk::atlas::resolve_manifest(repo / "atlas" / "lhdl_hip.textproto",
                                           {.data_root = bench::default_data_root(repo)});
      c.model_name = "lhdl";
    } else {
      model = msk::model::make_phantom_model();
      c.model_name = "phantom";
    }
    std::vector<bus::Vendor> vendors;
    if (vendor == "both")
      vendors = {bus::Vendor::cyclone, bus::Vendor::fastdds};
    else
      vendors = {bus::parse_vendor(vendor)};
    for (const auto v : vendors) {
      c.vendor = v;
      if (c.serve_s > 0) {
        bench::run_serve(model, c);
        break;
      }
      bench::log("viewer latency, %s, %s, %llu frames at %.0f Hz", std::string(bus::to_string(v)).c_str(),
                 c.model_name.c_str(), static_cast<unsigned long long>(c.frames), c.rate_hz);
      bench::run_latency_bench(model, c);
    }
    return 0;
  } catch (const std::exception& e) {
    bench::log("failed: %s", e.what());
    return 1;
  }
}
