// msk-bench-fibres: the fibres service's cost (issues 7 and 24).
//   decompose  fibres::decompose of one LHDL muscle (--muscle, default the gluteus maximus,
//              15K triangles) at 100 × 15 (target ≤ 5 ms) and 256 × 50 (target ≤ 15 ms),
//              and of every other LHDL muscle at 100 × 15: median and min of --repetitions
//              runs, with the harmonic field's share (decompose_ms, cold); and the same from a
//              DecompositionBasis built beforehand (decompose_warm_ms)
//   per frame  every LHDL muscle decomposed at 100 × 15 once, then over hip_flexion.mot: the
//              embedded update (SurfaceBinding::evaluate on the deformed surfaces of the
//              frame; 4 muscles × 100 fibres × 16 points, target ≤ 0.5 ms) and the kinematic
//              one (KinematicFibres::evaluate from the bone motions)
//   --quick    2 repetitions, 100 × 15 only, 50 frames (CI's correctness run)
// Results are JSON lines on stdout; diagnostics go to stderr.
#include "common.hpp"
#include "decomposition_bench.hpp"
#include "per_frame_bench.hpp"

#include <atlas/manifest.hpp>
#include <runtime/memory_policy.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#ifndef MSK_BENCH_SOURCE_DIR
#define MSK_BENCH_SOURCE_DIR "."
#endif

namespace {

namespace fs = std::filesystem;

/// Runs `part`; an exception is logged and clears `ok`, so the other parts still run.
template <typename F>
void guarded(const char* what, bool& ok, F&& part) {
  try {
    part();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-bench-fibres: %s failed: %s\n", what, e.what());
    ok = false;
  }
}

/// The decompositions to time: `primary` at 100 × 15 (and 256 × 50 unless `quick`), every
/// other muscle of `model` at 100 × 15.
std::vector<bench::DecompositionCase> decomposition_cases(const msk::model::PatientModel& model,
                                                          const std::string& primary, int repetitions, bool quick) {
  std::vector<bench::DecompositionCase> cases{{primary, 100, 15, repetitions, 5.0}};
  if (!quick) cases.push_back({primary, 256, 50, repetitions, 15.0});
  for (const auto& m : model.muscles)
    if (m.name != primary) cases.push_back({m.name, 100, 15, repetitions, 0.0});
  return cases;
}

/// Loads the LHDL hip atlas and times every decomposition case on it.
void run_decompositions(const fs::path& data, const fs::path& repo, const std::string& primary, int repetitions,
                        bool quick, bool& ok) {
  const auto model = msk::atlas::resolve_manifest(repo / "atlas" / "lhdl_hip.textproto", {.data_root = data});
  for (const auto& c : decomposition_cases(model, primary, repetitions, quick))
    guarded("decomposition", ok,
            [&] { bench::run_decomposition_bench(model, "LHDL hip atlas (lhdl_hip.textproto)", c); });
}

}  // namespace

int main(int argc, char** argv) {
  // The allocator policy of msk-fibres, so the figures are the service's.
  msk::runtime::keep_freed_memory();
  const fs::path repo = MSK_BENCH_SOURCE_DIR;
  CLI::App app{"msk-bench-fibres: fibre decomposition time and the per-frame fibre updates"};
  bool quick = false;
  std::string data_root = bench::default_data_root(repo).string();
  std::string muscle = "gluteus_maximus_r";
  int repetitions = 11;
  bench::PerFrameOptions per_frame;
  app.add_flag("--quick", quick, "2 repetitions, 100 x 15 only, 50 frames");
  app.add_option("--data-root", data_root, "the shared data folder")->capture_default_str();
  app.add_option("--repetitions", repetitions, "timed decompositions per case")->capture_default_str();
  app.add_option("--muscle", muscle, "the LHDL muscle timed at 100 x 15 and 256 x 50")->capture_default_str();
  app.add_option("--frames", per_frame.frames, "timed frames of each per-frame update")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (quick && app.count("--repetitions") == 0) repetitions = 2;
  if (quick && app.count("--frames") == 0) per_frame.frames = 50;
  try {
    bool ok = true;
    guarded("decomposition", ok, [&] { run_decompositions(data_root, repo, muscle, repetitions, quick, ok); });
    guarded("per-frame update", ok, [&] { bench::run_per_frame_bench(bench::lhdl_sweep(data_root, repo), per_frame); });
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-bench-fibres: %s\n", e.what());
    return 1;
  }
}
