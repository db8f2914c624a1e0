// msk-wrapping: the wrapping service. Follows the patient model and the region poses on the
// bus, publishes every muscle's wrapped lines of action and deformed surface per frame;
// optionally writes the deformed surfaces as a VTP series with one .pvd per muscle.
#include <wrapping_node/series_writer.hpp>
#include <wrapping_node/wrapping_node.hpp>

#include <cli/bus_flags.hpp>
#include <cli/main_failure.hpp>
#include <cli/replica_flags.hpp>
#include <cli/share_flags.hpp>
#include <runtime/run_loop.hpp>

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <optional>

namespace {

// Per-muscle worst figures over the run, printed at exit.
class WorstFigures {
 public:
  void add(const msk::wrapping::MuscleResult& r) {
    std::lock_guard lock(mutex_);
    auto& w = worst_[r.muscle];
    w.volume = std::max(w.volume, std::abs(r.frame->volume_error_percent));
    w.drift = std::max(w.drift, r.frame->attachment_drift_m);
    w.ms = std::max(w.ms, r.frame->solve_time_s * 1e3);
    w.penetrating = std::max(w.penetrating, r.frame->penetrating_vertices);
    ++w.frames;
  }
  void print() const {
    std::lock_guard lock(mutex_);
    for (const auto& [m, w] : worst_)
      std::printf(
          "msk-wrapping: %-20s %llu meshes, volume error max %.4f %%, attachment drift max %.3f mm, "
          "penetrating max %d, solve max %.1f ms\n",
          m.c_str(), static_cast<unsigned long long>(w.frames), w.volume, w.drift * 1e3, w.penetrating, w.ms);
  }

 private:
  struct Worst {
    double volume = 0, drift = 0, ms = 0;
    int penetrating = 0;
    uint64_t frames = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::string, Worst> worst_;
};

std::string counters_text(const msk::wrapping::WrappingCounters& c) {
  char line[256];
  std::snprintf(line, sizeof line, "%llu frames in, %llu line sets, %llu meshes, %llu dropped, %llu muscle errors",
                static_cast<unsigned long long>(c.frames_in), static_cast<unsigned long long>(c.line_sets_out),
                static_cast<unsigned long long>(c.meshes_out), static_cast<unsigned long long>(c.meshes_dropped),
                static_cast<unsigned long long>(c.muscle_errors));
  return line;
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{"msk-wrapping: region poses in, wrapped lines of action and volume-preserving deformed muscles out"};
  msk::cli::BusFlags b;
  msk::cli::ShareFlags share;
  msk::cli::ReplicaFlags replica;
  msk::runtime::RunFlags run;
  std::string subject, vtp_dir;
  bool no_deform = false, impenetrable = false, impenetrable_muscles = false;
  double rate_hz = 100;
  b.add_to(app);
  share.add_to(app);
  replica.add_to(app);
  run.add_to(app, "stop after publishing the lines of this many frames");
  app.add_option("--model-subject", subject, "patient model to follow (default: the first announced)");
  app.add_flag("--no-deform", no_deform, "publish lines of action only");
  bool derivatives = false;
  app.add_flag("--surface-derivatives", derivatives,
               "with each deformed surface its derivative along every coordinate its lines cross (for fibre moment "
               "arms; two more deformations per coordinate)");
  app.add_flag("--impenetrable", impenetrable, "push muscle vertices out of the origin and insertion bones");
  app.add_flag("--impenetrable-muscles", impenetrable_muscles,
               "push muscle vertices out of neighbouring muscles (their latest deformed surfaces)");
  app.add_option("--vtp-dir", vtp_dir, "write the deformed surfaces as a VTP series with one .pvd per muscle");
  app.add_option("--rate", rate_hz, "frame rate used for the .pvd time steps (Hz)")->check(CLI::PositiveNumber);
  int parallel = 0;
  app.add_option("--parallel", parallel, "muscles deformed at once (0: hardware threads - 1, at least 2)");
  CLI11_PARSE(app, argc, argv);
  msk::runtime::install_stop_signals();
  const bus::ParticipantOptions po = b.participant("msk-wrapping");
  bus::Participant participant(po);
  msk::wrapping::WrappingNodeOptions o{
      .model_subject = subject, .deform = !no_deform, .surface_derivatives = derivatives && !no_deform};
  o.deformation.bone_impenetrability = impenetrable;
  o.muscle_impenetrability = impenetrable_muscles;
  o.parallel_muscles = parallel;
  o.share = share.share();
  o.replica = replica.options();
  msk::wrapping::WrappingNode node(participant, o);
  std::optional<msk::wrapping::SeriesWriter> series;
  if (!vtp_dir.empty()) series.emplace(vtp_dir, rate_hz);
  WorstFigures worst;
  node.on_mesh([&](const msk::wrapping::MuscleResult& r) {
    if (!r.frame) return;
    worst.add(r);
    if (series) series->add(r, node.model());
  });
  std::printf("msk-wrapping: waiting for a model and region poses on domain %u\n", po.domain);
  std::fflush(stdout);
  std::shared_ptr<const msk::model::PatientModel> announced;
  msk::runtime::run_loop("msk-wrapping", run,
                         {.spin =
                              [&](std::chrono::milliseconds timeout) {
                                const auto n = static_cast<uint64_t>(node.spin_once(timeout));
                                if (node.model() && node.model() != announced) {
                                  announced = node.model();
                                  std::printf("msk-wrapping: %s\n", node.report().message.c_str());
                                  std::fflush(stdout);
                                }
                                return n;
                              },
                          .progress = [&] { return counters_text(node.counters()); },
                          .last_error = [&] { return node.last_error(); },
                          .status = &node.status()});
  node.wait_idle(std::chrono::seconds(30));
  std::printf("msk-wrapping: done: %s\n", counters_text(node.counters()).c_str());
  worst.print();
  if (series) {
    series->finish();
    if (const auto e = series->last_error(); !e.empty())
      std::fprintf(stderr, "msk-wrapping: VTP series: %s\n", e.c_str());
  }
  return 0;
} catch (const std::exception& e) {
  return msk::cli::report_failure("msk-wrapping", e);
}
