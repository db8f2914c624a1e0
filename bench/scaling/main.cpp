// msk-bench-scaling: wall time, peak memory and landmark residual of each scaling method.
//   default  the LHDL hip atlas (both iliac bones, sacrum, femur, four muscles) scaled to the
//            subject of vicon-walking/walking_1.c3d: the atlas decimated once (pre-processing),
//            Laplacian full resolution, Laplacian multi-resolution on that decimated atlas,
//            thin-plate spline, marker pair
//   --quick  the phantom scaled to the phantom patient (CI's correctness run)
// Each method runs in its own forked process so its peak resident set is its own.
#include "json_line.hpp"

#include <atlas/manifest.hpp>
#include <io/c3d.hpp>
#include <model/phantom.hpp>
#include <scaling/patient_landmarks.hpp>
#include <scaling/phantom_patient.hpp>
#include <scaling/scaling.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Case {
  std::string metric;
  msk::scaling::Method method;
  bool multi_resolution;
  const msk::model::PatientModel* low_resolution = nullptr;
};

msk::scaling::PatientLandmarks walking_subject(const fs::path& data, const fs::path& repo) {
  const auto trial = msk::io::read_c3d(data / "vicon-walking" / "walking_1.c3d").trial;
  auto p = msk::scaling::landmarks_from_static_trial(
      trial, msk::scaling::read_marker_mapping(repo / "atlas" / "lhdl_vicon_walking_mapping.csv"), {.frame_count = 10});
  auto at = [&](const char* n) { return p.find(n)->position; };
  p.landmarks.push_back(
      {.name = "HJC",
       .position = msk::scaling::regression_hip_centre(at("R_ASIS"), at("L_ASIS"), at("R_PSIS"), at("L_PSIS"), true),
       .kind = msk::scaling::LandmarkKind::derived});
  return p;
}

void run(const std::string& input, const msk::model::PatientModel& atlas, const msk::scaling::PatientLandmarks& patient,
         const Case& c) {
  msk::scaling::ScalingOptions o{.method = c.method};
  o.laplacian.multi_resolution = c.multi_resolution;
  o.laplacian.low_resolution = c.low_resolution;
  const auto r = msk::scaling::scale_model(atlas, patient, o).report;
  bench::JsonLine()
      .add("bench", "scaling")
      .add("metric", c.metric)
      .add("value", r.seconds)
      .add("unit", "s")
      .add("input", input)
      .add("peak_rss_mb", r.peak_rss_mb)
      .add("landmark_rms_mm", r.landmark_rms_m * 1e3)
      .add("landmark_max_mm", r.landmark_max_m * 1e3)
      .add("vertices_solved", r.vertices)
      .add("decimation_s", r.decimation_seconds)
      .add("report_s", r.report_seconds)
      .emit();
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  const char* env = std::getenv("MSK_DATA_ROOT");
  fs::path data = env != nullptr ? fs::path(env) : fs::path(MSK_BENCH_SOURCE_DIR) / ".." / "shared" / "data";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--data-root") == 0 && i + 1 < argc) {
      data = argv[++i];
    } else {
      std::fprintf(stderr, "usage: msk-bench-scaling [--quick] [--data-root DIR]\n");
      return 2;
    }
  }
  try {
    const fs::path repo = MSK_BENCH_SOURCE_DIR;
    const auto atlas = quick ? msk::model::make_phantom_model()
                             : msk::atlas::resolve_manifest(repo / "atlas" / "lhdl_hip.textproto", {.data_root = data});
    const auto patient =
        quick ? msk::scaling::phantom_patient_landmarks(atlas, msk::scaling::phantom_patient_truth(atlas))
              : walking_subject(data, repo);
    const std::string input = quick ? "phantom" : "lhdl_hip to walking_1.c3d";
    // The seed's pre-processing step, timed on its own: decimating the atlas once.
    const auto t0 = std::chrono::steady_clock::now();
    const auto low = msk::scaling::decimate_atlas(atlas, 0.1);
    bench::JsonLine()
        .add("bench", "scaling")
        .add("metric", "decimate_atlas_s")
        .add("value", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count())
        .add("unit", "s")
        .add("input", input)
        .emit();
    const Case cases[] = {{"laplacian_s", msk::scaling::Method::laplacian, false},
                          {"laplacian_multi_resolution_s", msk::scaling::Method::laplacian, true, &low},
                          {"tps_s", msk::scaling::Method::thin_plate_spline, false},
                          {"marker_pair_s", msk::scaling::Method::marker_pair, false}};
    for (const auto& c : cases) {
      std::fflush(stdout);
      const pid_t pid = fork();
      if (pid == 0) {
        int status = 0;
        try {
          run(input, atlas, patient, c);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "msk-bench-scaling: %s: %s\n", c.metric.c_str(), e.what());
          status = 1;
        }
        std::fflush(stdout);
        _exit(status);
      }
      int status = 0;
      waitpid(pid, &status, 0);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return 1;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-bench-scaling: %s\n", e.what());
    return 1;
  }
  return 0;
}
