// msk-fibres: the fibres service. Follows the patient model on the bus, decomposes each muscle
// into fibres once per model revision, and publishes every muscle's fibres (points, lengths,
// rest lengths) per frame on muscle/fibres: embedded in the deformed surfaces of muscle/mesh,
// or (--mode kinematic) blended between the bones of motion/regions.
#include <fibres_node/fibres_node.hpp>

#include <cli/bus_flags.hpp>
#include <cli/main_failure.hpp>
#include <cli/replica_flags.hpp>
#include <cli/share_flags.hpp>
#include <runtime/memory_policy.hpp>
#include <runtime/run_loop.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <set>

namespace {

using ull = unsigned long long;

/// Per muscle over the run: fibre sets, and the range of the frame's mean fibre length (m).
class LengthRanges {
 public:
  void add(const msk::fibres::FibreResult& r) {
    if (!r.frame || r.frame->lengths.empty()) return;
    const auto& l = r.frame->lengths;
    const double mean = std::accumulate(l.begin(), l.end(), 0.0) / static_cast<double>(l.size());
    std::lock_guard lock(mutex_);
    auto& m = muscles_[r.muscle];
    ++m.sets;
    m.shortest = std::min(m.shortest, mean);
    m.longest = std::max(m.longest, mean);
  }
  void print(const msk::fibres::FibresNode& node) const {
    std::lock_guard lock(mutex_);
    for (const auto& [name, m] : muscles_) {
      std::printf("msk-fibres: %-20s %llu fibre sets, mean fibre length %.1f .. %.1f mm", name.c_str(), ull(m.sets),
                  m.shortest * 1e3, m.longest * 1e3);
      if (const auto d = node.decomposition(name)) {
        const auto& rest = d->rest().lengths;
        std::printf(" (rest %.1f mm)", std::accumulate(rest.begin(), rest.end(), 0.0) / double(rest.size()) * 1e3);
      }
      std::printf("\n");
    }
  }

 private:
  struct Muscle {
    uint64_t sets = 0;
    double shortest = std::numeric_limits<double>::infinity(), longest = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::string, Muscle> muscles_;
};

std::string counters_text(const msk::fibres::FibresCounters& c) {
  char line[320];
  std::snprintf(line, sizeof line,
                "%llu frames in, %llu fibre sets, %llu dropped, %llu decompositions, %llu bad samples, "
                "%llu muscle errors, mean latency %.2f ms",
                ull(c.frames_in), ull(c.fibre_sets_out), ull(c.dropped), ull(c.decompositions), ull(c.bad_samples),
                ull(c.muscle_errors), c.mean_latency_s * 1e3);
  return line;
}

/// Prints the model once it is followed and each muscle's decomposition once it is done.
class Announcer {
 public:
  void update(const msk::fibres::FibresNode& node, msk::fibres::FibreMode mode) {
    const auto& m = node.model();
    if (!m) return;
    if (m != model_) {
      model_ = m;
      done_.clear();
      std::printf("msk-fibres: following '%s' revision %u (%zu muscles, %s mode)\n", m->subject.c_str(), m->revision,
                  m->muscles.size(), msk::fibres::to_string(mode));
    }
    for (const auto& muscle : m->muscles) {
      const auto d = done_.contains(muscle.name) ? nullptr : node.decomposition(muscle.name);
      if (!d) continue;
      done_.insert(muscle.name);
      std::printf("msk-fibres: decomposed %s: %d fibres x %d segments in %.1f ms\n", muscle.name.c_str(),
                  d->rest().fibres, d->rest().segments, d->seconds() * 1e3);
    }
    std::fflush(stdout);
  }

 private:
  std::shared_ptr<const msk::model::PatientModel> model_;
  std::set<std::string> done_;
};

void add_options(CLI::App& app, msk::cli::BusFlags& b, msk::cli::ShareFlags& share, msk::cli::ReplicaFlags& replica,
                 msk::fibres::FibresNodeOptions& o, msk::runtime::RunFlags& r, std::string& mode, std::string& kind) {
  b.add_to(app);
  share.add_to(app);
  replica.add_to(app);
  r.add_to(app, "stop after this many input samples");
  app.add_option("--model-subject", o.model_subject, "patient model to follow (default: the first announced)");
  app.add_option("--mode", mode, "embedded (deformed surfaces of muscle/mesh) or kinematic (motion/regions)");
  app.add_option("--fibres", o.fibres, "fibres per muscle (0: the model's per-muscle count)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--segments", o.segments, "segments per fibre (0: the model's per-muscle count)")
      ->check(CLI::Range(0, 10000));
  app.add_option("--template", kind,
                 "fibre template of every muscle: parallel, pennate, curved or fanned "
                 "(default: each muscle's)");
  app.add_option("--vtp-dir", o.vtp_dir, "write the fibres as a VTP polyline series with one .pvd per muscle");
  app.add_option("--rate", o.series_rate_hz, "frame rate used for the .pvd time steps (Hz)")
      ->check(CLI::PositiveNumber);
}

int run(msk::fibres::FibresNode& node, const msk::fibres::FibresNodeOptions& o, const msk::runtime::RunFlags& r,
        LengthRanges& ranges) {
  Announcer announcer;
  msk::runtime::run_loop("msk-fibres", r,
                         {.spin =
                              [&](std::chrono::milliseconds timeout) {
                                const auto n = static_cast<uint64_t>(node.spin_once(timeout));
                                announcer.update(node, o.mode);
                                return n;
                              },
                          .progress = [&] { return counters_text(node.counters()); },
                          .last_error = [&] { return node.last_error(); },
                          .status = &node.status()});
  node.wait_idle(std::chrono::seconds(30));
  announcer.update(node, o.mode);
  std::printf("msk-fibres: done: %s\n", counters_text(node.counters()).c_str());
  ranges.print(node);
  if (o.vtp_dir) {
    const auto written = node.finish_series();
    std::printf("msk-fibres: %zu fibre series (.pvd) in %s\n", written.size(), o.vtp_dir->c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) try {
  // Each decomposition on a muscle's worker would otherwise fault its whole heap in afresh.
  msk::runtime::keep_freed_memory();
  CLI::App app{"msk-fibres: muscle surfaces or region poses in, fibres (points, lengths) per muscle per frame out"};
  msk::cli::BusFlags b;
  msk::cli::ShareFlags share;
  msk::cli::ReplicaFlags replica;
  msk::fibres::FibresNodeOptions o;
  msk::runtime::RunFlags r;
  std::string mode = "embedded", kind;
  add_options(app, b, share, replica, o, r, mode, kind);
  CLI11_PARSE(app, argc, argv);
  msk::runtime::install_stop_signals();
  o.mode = msk::fibres::parse_fibre_mode(mode);
  if (!kind.empty()) o.template_kind = msk::fibres::parse_template_kind(kind);
  o.share = share.share();
  o.replica = replica.options();
  const bus::ParticipantOptions po = b.participant("msk-fibres");
  bus::Participant participant(po);
  msk::fibres::FibresNode node(participant, o);
  LengthRanges ranges;
  node.on_fibres([&](const msk::fibres::FibreResult& result) { ranges.add(result); });
  std::printf("msk-fibres: waiting for a model and %s on domain %u\n",
              o.mode == msk::fibres::FibreMode::embedded ? msk::fibres::topics::meshes : msk::fibres::topics::regions,
              po.domain);
  std::fflush(stdout);
  return run(node, o, r, ranges);
} catch (const std::exception& e) {
  return msk::cli::report_failure("msk-fibres", e);
}
