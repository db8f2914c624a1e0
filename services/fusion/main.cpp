// msk-fusion: the fusion service. Follows the patient model and a marker stream on the bus,
// publishes region poses and joint centres for every frame; optionally writes the joint
// coordinates of the run to an OpenSim .mot at exit.
#include "ik_outputs.hpp"
#include <fusion_node/fusion_flags.hpp>
#include <fusion_node/fusion_node.hpp>

#include <bus/errors.hpp>
#include <cli/bus_flags.hpp>
#include <cli/main_failure.hpp>
#include <cli/replica_flags.hpp>
#include <io/error.hpp>
#include <io/mot.hpp>
#include <runtime/run_loop.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

namespace {

// The joint coordinates of every fused frame, for the .mot.
struct CoordinateLog {
  std::vector<std::string> names;
  std::vector<double> times;
  std::vector<std::vector<double>> rows;
  void add(const msk::fusion::FusionFrame& f, const msk::fusion::FusionEngine& engine, double rate_hz) {
    if (names.empty())
      for (const auto& j : f.joints)
        for (const auto& c : engine.model().find_joint(j.joint)->coordinates) names.push_back(c.name);
    std::vector<double> row;
    for (const auto& j : f.joints) row.insert(row.end(), j.coordinates.begin(), j.coordinates.end());
    if (row.size() != names.size()) return;  // a model with other joints arrived mid-run
    times.push_back(static_cast<double>(f.frame_index) / rate_hz);
    rows.push_back(std::move(row));
  }
  void write(const std::string& path) const {
    msk::io::CoordinateTrial t{.name = "msk-fusion joint coordinates", .names = names, .times_s = times};
    t.values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(names.size()));
    for (size_t r = 0; r < rows.size(); ++r)
      for (size_t c = 0; c < names.size(); ++c)
        t.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
    t.translational.assign(names.size(), 0);
    msk::io::write_mot(path, t, {.in_degrees = true});
  }
};

// Per-region residuals and solve counts over the run, printed at exit.
struct RegionSummary {
  std::vector<std::string> names;
  std::vector<uint64_t> solved, frames;
  std::vector<double> residual_sum;
  uint64_t retargeted = 0, fused = 0, ik_frames = 0, ik_converged = 0;
  double length_error_sum = 0;
  void add(const msk::fusion::FusionFrame& f) {
    ++fused;
    if (f.retargeted) ++retargeted, length_error_sum += f.retarget_length_error_m;
    if (f.inverse_kinematics) ++ik_frames, ik_converged += f.inverse_kinematics->converged ? 1 : 0;
    if (names.size() != f.regions.size()) {
      names.clear();
      for (const auto& r : f.regions) names.push_back(r.region);
      solved.assign(names.size(), 0), frames.assign(names.size(), 0), residual_sum.assign(names.size(), 0);
    }
    for (size_t i = 0; i < f.regions.size(); ++i) {
      ++frames[i];
      if (f.regions[i].quality == msk::fusion::PoseQuality::unsolved) continue;
      ++solved[i];
      residual_sum[i] += f.regions[i].residual_rms;
    }
  }
  void print(const msk::fusion::FusionEngine* engine) const {
    for (size_t i = 0; i < names.size(); ++i)
      std::printf("msk-fusion: region %-12s solved %llu/%llu frames, residual RMS mean %.2f mm\n", names[i].c_str(),
                  static_cast<unsigned long long>(solved[i]), static_cast<unsigned long long>(frames[i]),
                  solved[i] ? residual_sum[i] / static_cast<double>(solved[i]) * 1e3 : 0.0);
    if (!engine) return;
    if (ik_frames > 0)
      std::printf("msk-fusion: inverse kinematics converged in %llu/%llu frames\n",
                  static_cast<unsigned long long>(ik_converged), static_cast<unsigned long long>(ik_frames));
    if (const auto* skeleton = engine->skeleton())
      std::printf(
          "msk-fusion: retargeted %llu/%llu frames onto a skeleton of %zu points, largest segment length error per "
          "frame mean %.2f mm\n",
          static_cast<unsigned long long>(retargeted), static_cast<unsigned long long>(fused),
          skeleton->skeleton.points.size(),
          retargeted ? length_error_sum / static_cast<double>(retargeted) * 1e3 : 0.0);
    const auto& joints = engine->model().joints;
    for (size_t j = 0; j < joints.size(); ++j) {
      const auto& k = engine->functional_centres()[j];
      const auto& s = engine->functional_sphere_centres()[j];
      if (!k || !s) continue;
      std::printf(
          "msk-fusion: functional centre of %s: Kirk %.1f mm from the model's (confidence %.2f, conditioning "
          "%.3f), sphere fit %.1f mm\n",
          joints[j].name.c_str(), (k->centre - joints[j].centre).norm() * 1e3, k->confidence, k->conditioning,
          (s->centre - joints[j].centre).norm() * 1e3);
    }
  }
};

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{
      "msk-fusion: markers in, region poses and joint centres out (registration, calibration, "
      "functional joint centres, Kalman retargeting)"};
  msk::cli::BusFlags b;
  msk::cli::ReplicaFlags replica;
  msk::fusion::FusionFlags fusion;
  std::string write_mot, marker_errors;
  msk::runtime::RunFlags run;
  b.add_to(app);
  replica.add_to(app);
  run.add_to(app, "stop after fusing this many frames");
  fusion.add_to(app);
  app.add_option("--write-mot", write_mot,
                 "write the joint coordinates of every fused frame to this .mot at exit (with inverse kinematics: "
                 "every coordinate of the OpenSim model, as OpenSim's IK tool writes it)");
  app.add_option("--write-marker-errors", marker_errors,
                 "with inverse kinematics: write each frame's total squared, RMS and largest marker error to this "
                 ".sto at exit (OpenSim's _ik_marker_errors.sto)");
  size_t wait_subscribers = 0;
  app.add_option("--wait-subscribers", wait_subscribers,
                 "before fusing, wait (up to 60 s) until this many readers of motion/regions have matched this "
                 "writer, as each tells on status/matches; frames queue meanwhile");
  CLI11_PARSE(app, argc, argv);
  msk::runtime::install_stop_signals();

  msk::fusion::FusionNodeOptions o = fusion.node_options();
  o.replica = replica.options();
  if (!marker_errors.empty() && !o.fusion.inverse_kinematics)
    throw std::invalid_argument("--write-marker-errors needs an OpenSim model (--ik-setup or --osim)");
  std::optional<msk::fusion::cli::IkFiles> ik_files;
  if (o.fusion.inverse_kinematics) ik_files.emplace(o.fusion.inverse_kinematics);

  const bus::ParticipantOptions po = b.participant("msk-fusion");
  bus::Participant participant(po);
  msk::fusion::FusionNode node(participant, std::move(o));
  CoordinateLog log;
  RegionSummary summary;
  node.on_frame([&](const msk::fusion::FusionFrame& f, const msk::fusion::FusionEngine& e) {
    summary.add(f);
    if (ik_files)
      ik_files->add(f, e.frame_rate_hz());
    else if (!write_mot.empty())
      log.add(f, e, e.frame_rate_hz());
  });
  std::printf("msk-fusion: waiting for a model and a marker set on domain %u\n", po.domain);
  std::fflush(stdout);
  if (wait_subscribers > 0) {
    if (!node.wait_for_readers_matched(wait_subscribers, std::chrono::seconds(60)))
      throw std::runtime_error("fewer than " + std::to_string(wait_subscribers) +
                               " readers of motion/regions had matched this writer after 60 s (a reader "
                               "tells so on status/matches)");
  }

  msk::runtime::run_loop(
      "msk-fusion", run,
      {.spin = [&](std::chrono::milliseconds timeout) { return static_cast<uint64_t>(node.spin_once(timeout)); },
       .progress =
           [&] {
             const auto& c = node.counters();
             char line[200];
             std::snprintf(line, sizeof line, "%llu frames in, %llu fused, %llu bad, mean latency %.3f ms",
                           static_cast<unsigned long long>(c.frames_in),
                           static_cast<unsigned long long>(c.frames_out),
                           static_cast<unsigned long long>(c.bad_samples), c.mean_latency_s * 1e3);
             return std::string(line);
           },
       .last_error = [&] { return node.last_error(); },
       .status = &node.status()});
  if (!node.flush(std::chrono::seconds(5)))
    std::fprintf(stderr, "msk-fusion: some reader had not acknowledged every frame after 5 s\n");
  const auto& c = node.counters();
  std::printf("msk-fusion: done: %llu frames fused, %llu dropped, %llu bad samples, mean latency %.3f ms\n",
              static_cast<unsigned long long>(c.frames_out), static_cast<unsigned long long>(c.frames_dropped),
              static_cast<unsigned long long>(c.bad_samples), c.mean_latency_s * 1e3);
  summary.print(node.engine());
  if (ik_files) {
    ik_files->write(write_mot, marker_errors);
  } else if (!write_mot.empty()) {
    log.write(write_mot);
    std::printf("msk-fusion: wrote %zu frames of %zu coordinates to %s\n", log.rows.size(), log.names.size(),
                write_mot.c_str());
  }
  return 0;
} catch (const std::exception& e) {
  return msk::cli::report_failure("msk-fusion", e);
}
