/// \file Per-frame time of whole-model inverse kinematics (libs/kinematics) on gait2392
/// subject01_walk1 with OpenSim's setup file (compute.hpp).
#include "compute.hpp"

#include "json_line.hpp"
#include "stats.hpp"

#include <io/ik_setup.hpp>
#include <io/osim.hpp>
#include <io/trc.hpp>
#include <kinematics/ik_tasks.hpp>
#include <kinematics/inverse.hpp>

#include <chrono>

namespace bench {

void bench_inverse_kinematics(const std::filesystem::path& data, const ComputeOptions& o) {
  const auto dir = data / "gait2392-subject01";
  const auto setup = msk::io::read_ik_setup(dir / "subject01_Setup_IK.xml");
  const msk::kinematics::Multibody mb(msk::io::read_osim(dir / setup.model_file));
  const auto trial = msk::io::read_trc(dir / setup.marker_file).trial;
  const auto tasks = msk::kinematics::ik_tasks(mb, &setup, trial.marker_names);
  msk::kinematics::InverseKinematics ik(mb, tasks.markers, tasks.coordinates, {.accuracy = setup.accuracy});
  std::vector<std::vector<Eigen::Vector3d>> observed;
  std::vector<std::vector<uint8_t>> valid;
  for (Eigen::Index f = 0; f < trial.frame_count(); ++f) {
    const double t = trial.times_s[static_cast<size_t>(f)];
    if (setup.time_range && (t < (*setup.time_range)[0] - 1e-9 || t > (*setup.time_range)[1] + 1e-9)) continue;
    auto& x = observed.emplace_back();
    auto& v = valid.emplace_back();
    for (const size_t c : tasks.trial_marker) {
      x.push_back(trial.position(f, static_cast<Eigen::Index>(c)));
      v.push_back(trial.is_valid(f, static_cast<Eigen::Index>(c)) ? 1 : 0);
    }
  }
  // Passes over the trial in order, so each frame starts from the one before (the first of a
  // pass from the last: a jump, as when a live trial loops).
  std::vector<double> us, iterations;
  for (int i = 0; i < o.warmup_frames; ++i) ik.solve(observed[static_cast<size_t>(i) % observed.size()], valid[0]);
  uint64_t not_converged = 0;
  while (us.size() < static_cast<size_t>(o.min_frames))
    for (size_t f = 0; f < observed.size(); ++f) {
      const auto t0 = std::chrono::steady_clock::now();
      const auto& s = ik.solve(observed[f], valid[f]);
      us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      iterations.push_back(s.iterations);
      not_converged += s.converged ? 0 : 1;
    }
  JsonLine j;
  j.add("bench", "fusion").add("metric", "inverse_kinematics_us").add("case", "gait2392").add("stat", "median");
  j.add("value", median(us)).add("unit", "us").add("p99_us", quantile(us, 0.99));
  j.add("frames_timed", static_cast<uint64_t>(us.size())).add("trial_frames", static_cast<uint64_t>(observed.size()));
  j.add("coordinates", static_cast<uint64_t>(mb.coordinates().size()));
  j.add("marker_tasks", static_cast<uint64_t>(tasks.markers.size()));
  j.add("coordinate_tasks", static_cast<uint64_t>(tasks.coordinates.size()));
  j.add("iterations_median", median(iterations)).add("not_converged", not_converged);
  j.add("input", "subject01_simbody.osim, subject01_walk1.trc 0.5-2.5 s, subject01_Setup_IK.xml");
  j.add("target_us", 100.0).add("meets_target", median(us) <= 100.0);
  j.emit();
}

}  // namespace bench
