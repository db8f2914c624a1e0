/// \file Per-frame timings of registration, the fusion engine and retargeting (compute.hpp).
#include "compute.hpp"

#include "json_line.hpp"
#include "stats.hpp"

#include <fusion/calibration.hpp>
#include <fusion/engine.hpp>
#include <fusion/gait_phantom.hpp>
#include <fusion/registration.hpp>
#include <fusion/retargeting.hpp>

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace bench {
namespace {

using Clock = std::chrono::steady_clock;

/// Calls `step(frame, sequence)` over frames 0..n-1 again and again: `warmup` untimed calls,
/// then whole passes until at least `min_timed` calls have been timed. Returns µs per call.
template <class Step>
std::vector<double> time_frames(size_t n, const ComputeOptions& o, Step&& step) {
  if (n == 0) throw std::invalid_argument("no frames to time");
  uint64_t seq = 0;
  for (int i = 0; i < o.warmup_frames; ++i, ++seq) step(seq % n, seq);
  std::vector<double> us;
  us.reserve(static_cast<size_t>(o.min_frames) + n);
  while (us.size() < static_cast<size_t>(o.min_frames))
    for (size_t f = 0; f < n; ++f, ++seq) {
      const auto t0 = Clock::now();
      step(f, seq);
      us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    }
  return us;
}

/// The fields every per-frame timing line has.
JsonLine timing_line(const char* metric, const std::string& case_name, const std::vector<double>& us) {
  JsonLine j;
  j.add("bench", "fusion").add("metric", metric).add("case", case_name).add("stat", "median");
  j.add("value", median(us)).add("unit", "us");
  j.add("p99_us", quantile(us, 0.99)).add("frames_timed", static_cast<uint64_t>(us.size()));
  return j;
}

/// Quality counts over one pass of estimates.
struct QualityTally {
  uint64_t good = 0, degraded = 0, unsolved = 0, rejected = 0;
  void add(const std::vector<msk::fusion::RegionEstimate>& regions) {
    for (const auto& e : regions) {
      good += e.quality == msk::fusion::PoseQuality::good;
      degraded += e.quality == msk::fusion::PoseQuality::degraded;
      unsolved += e.quality == msk::fusion::PoseQuality::unsolved;
      rejected += e.markers_rejected;
    }
  }
  void into(JsonLine& j) const {
    j.add("region_frames_good", good).add("region_frames_degraded", degraded).add("region_frames_unsolved", unsolved);
    j.add("markers_rejected", rejected);
  }
};

}  // namespace

void bench_registration(const FusionCase& c, const ComputeOptions& o) {
  const auto& names = c.trial.marker_names;
  auto markers = msk::fusion::make_marker_model(c.model, names, c.markers);
  if (!c.clusters.empty())
    markers =
        msk::fusion::calibrate_clusters(c.model, markers, c.trial, {.clusters = c.clusters, .frame_count = 20}).markers;
  size_t tracked_regions = 0;
  for (const auto& r : markers.regions) tracked_regions += r.markers.empty() ? 0 : 1;
  msk::fusion::FrameRegistrar reg(c.model, markers, names);
  const FrameData d = frame_data(c.trial);
  const size_t n = d.positions.size();
  QualityTally q;
  const auto us = time_frames(n, o, [&](size_t f, uint64_t seq) {
    const auto& est = reg.solve(d.positions[f], d.valid[f]);
    if (seq >= static_cast<uint64_t>(o.warmup_frames) && seq < static_cast<uint64_t>(o.warmup_frames) + n) q.add(est);
  });
  JsonLine j = timing_line("registration_us", c.name, us);
  j.add("input", c.input).add("regions", static_cast<uint64_t>(c.model.regions.size()));
  j.add("regions_with_markers", static_cast<uint64_t>(tracked_regions));
  j.add("tracked_markers", static_cast<uint64_t>(markers.marker_count()));
  j.add("stream_markers", static_cast<uint64_t>(names.size())).add("trial_frames", static_cast<uint64_t>(n));
  q.into(j);
  if (c.target_us > 0) j.add("target_us", c.target_us).add("meets_target", median(us) <= c.target_us);
  j.emit();
}

void bench_engine(const FusionCase& c, const ComputeOptions& o, msk::fusion::FusionSolver solver) {
  msk::fusion::FusionOptions fo;
  fo.markers = c.markers;
  fo.calibration.clusters = c.clusters;
  fo.calibration.frame_count = 20;
  fo.solver = solver;
  msk::fusion::FusionEngine engine(c.model, c.trial.marker_names, c.trial.frame_rate_hz, fo);
  const FrameData d = frame_data(c.trial);
  const auto us = time_frames(d.positions.size(), o,
                              [&](size_t f, uint64_t seq) { engine.process(seq, d.positions[f], d.valid[f]); });
  JsonLine j = timing_line("engine_process_us", c.name, us);
  j.add("input", c.input).add("regions", static_cast<uint64_t>(c.model.regions.size()));
  j.add("joints", static_cast<uint64_t>(c.model.joints.size()));
  j.add("solver", engine.inverse_kinematics() ? "inverse_kinematics" : "registration");
  j.add("note",
        "FusionEngine::process: per-region registration or whole-model inverse kinematics of the patient model "
        "(solver), joint centres and coordinates (cluster calibration over the first 20 frames, in the warm-up); "
        "no functional centres or retargeting");
  j.emit();
}

void bench_retargeting(const ComputeOptions& o, int phantom_frames, double scale) {
  const msk::fusion::GaitPhantomOptions go{.frames = phantom_frames};
  const auto walk = msk::fusion::make_gait_phantom(go);
  msk::fusion::RetargetingConstraints rc{.segment_lengths = msk::fusion::scaled_gait_lengths(go, scale)};
  for (const int p : {3, 7}) rc.feet.push_back({.point = p, .contact_height_m = 0.09, .contact_speed_m_s = 0.05});
  msk::fusion::MotionRetargeter filter(walk.skeleton, rc);
  const double dt = 1.0 / walk.rate_hz;
  const size_t n = walk.points.size();
  double worst_length = 0;
  int64_t iterations = 0;
  const auto us = time_frames(n, o, [&](size_t f, uint64_t seq) {
    if (f == 0 && seq > 0) filter.reset();  // a new pass starts a new walk
    const auto& r = filter.step(walk.points[f], dt);
    if (seq >= static_cast<uint64_t>(o.warmup_frames)) {
      worst_length = std::max(worst_length, r.max_length_error_m);
      iterations += r.iterations;
    }
  });
  JsonLine j = timing_line("retarget_us", "gait_phantom", us);
  j.add("input", "gait phantom, 9 points, ankles as feet (contact 0.09 m, 0.05 m/s)");
  j.add("scale", scale).add("trial_frames", static_cast<uint64_t>(n));
  j.add("mean_iterations", static_cast<double>(iterations) / static_cast<double>(us.size()));
  j.add("max_length_error_mm", worst_length * 1e3);
  j.add("target_us", 200.0).add("meets_target", median(us) <= 200.0);
  j.emit();
}

}  // namespace bench
