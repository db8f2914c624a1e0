// msk-wrapping: the wrapping service. Follows the patient model and the region poses on the
// bus, publishes every muscle's wrapped lines of action and deformed surface per frame;
// optionally writes the deformed surfaces as a VTP series with one .pvd per muscle.
#include "node/wrapping_node.hpp"

#include <cli/bus_flags.hpp>
#include <io/vtp.hpp>

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>

namespace {

std::atomic<bool> g_stop{false};

// Deformed surfaces to <dir>/<muscle>/<frame>.vtp and <dir>/<muscle>.pvd.
class SeriesWriter {
 public:
  explicit SeriesWriter(std::filesystem::path dir) : dir_(std::move(dir)) {}
  void add(const msk::wrapping::MuscleResult& r, const msk::model::PatientModel& model, double rate_hz) {
    if (!r.frame) return;
    const auto* muscle = model.find_muscle(r.muscle);
    const auto* part = muscle ? model.find_mesh(muscle->mesh_part) : nullptr;
    if (!part) return;
    std::lock_guard lock(mutex_);
    const auto folder = dir_ / r.muscle;
    std::filesystem::create_directories(folder);
    const auto file = folder / (std::to_string(r.frame_index) + ".vtp");
    msk::io::PolyData data{.mesh = {.vertices = r.frame->vertices, .triangles = part->mesh.triangles}};
    msk::io::write_vtp(file, data);
    series_[r.muscle].push_back({.timestep = static_cast<double>(r.frame_index) / rate_hz,
                                 .file = std::filesystem::path(r.muscle) / file.filename()});
  }
  void finish() const {
    for (const auto& [muscle, entries] : series_) msk::io::write_pvd(dir_ / (muscle + ".pvd"), entries);
  }

 private:
  std::filesystem::path dir_;
  std::mutex mutex_;
  std::map<std::string, std::vector<msk::io::PvdEntry>> series_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"msk-wrapping: region poses in, wrapped lines of action and volume-preserving deformed muscles out"};
  msk::cli::BusFlags b;
  std::string subject, vtp_dir;
  bool no_deform = false, impenetrable = false, impenetrable_muscles = false, quiet = false;
  double seconds = 0, rate_hz = 100;
  uint64_t max_frames = 0;
  b.add_to(app);
  app.add_option("--model-subject", subject, "patient model to follow (default: the first announced)");
  app.add_flag("--no-deform", no_deform, "publish lines of action only");
  app.add_flag("--impenetrable", impenetrable, "push muscle vertices out of the origin and insertion bones");
  app.add_flag("--impenetrable-muscles", impenetrable_muscles,
               "push muscle vertices out of neighbouring muscles (their latest deformed surfaces)");
  app.add_option("--vtp-dir", vtp_dir, "write the deformed surfaces as a VTP series with one .pvd per muscle");
  app.add_option("--rate", rate_hz, "frame rate used for the .pvd time steps (Hz)");
  app.add_option("--frames", max_frames, "stop after publishing the lines of this many frames");
  app.add_option("--seconds", seconds, "stop after this long (0: until SIGINT/SIGTERM)");
  app.add_flag("--quiet", quiet, "no per-second progress line");
  int parallel = 0;
  app.add_option("--parallel", parallel, "muscles deformed at once (0: hardware threads - 1)");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, [](int) { g_stop = true; });
  std::signal(SIGTERM, [](int) { g_stop = true; });
  try {
    const bus::ParticipantOptions po = b.participant("msk-wrapping");
    bus::Participant participant(po);
    msk::wrapping::WrappingNodeOptions o{.model_subject = subject, .deform = !no_deform};
    o.deformation.bone_impenetrability = impenetrable;
    o.muscle_impenetrability = impenetrable_muscles;
    o.parallel_muscles = parallel;
    msk::wrapping::WrappingNode node(participant, o);
    std::optional<SeriesWriter> series;
    if (!vtp_dir.empty()) series.emplace(vtp_dir);
    std::mutex model_mutex;
    // Per-muscle worst figures over the run.
    struct Worst {
      double volume = 0, drift = 0, ms = 0;
      int penetrating = 0;
      uint64_t frames = 0;
    };
    std::map<std::string, Worst> worst;
    node.on_mesh([&](const msk::wrapping::MuscleResult& r) {
      if (!r.frame) return;
      std::lock_guard lock(model_mutex);
      auto& w = worst[r.muscle];
      w.volume = std::max(w.volume, std::abs(r.frame->volume_error_percent));
      w.drift = std::max(w.drift, r.frame->attachment_drift_m);
      w.ms = std::max(w.ms, r.frame->solve_time_s * 1e3);
      w.penetrating = std::max(w.penetrating, r.frame->penetrating_vertices);
      ++w.frames;
      if (series) series->add(r, *node.model(), rate_hz);
    });
    std::printf("msk-wrapping: waiting for a model and region poses on domain %u\n", po.domain);
    std::fflush(stdout);
    const auto start = std::chrono::steady_clock::now();
    auto last_print = start;
    uint64_t frames = 0;
    std::string last_error;
    std::shared_ptr<const msk::model::PatientModel> announced;
    while (!g_stop) {
      frames += static_cast<uint64_t>(node.spin_once(std::chrono::milliseconds(100)));
      if (node.model() && node.model() != announced) {
        announced = node.model();
        std::printf("msk-wrapping: following '%s' revision %u (%zu muscles)\n", announced->subject.c_str(),
                    announced->revision, announced->muscles.size());
        std::fflush(stdout);
      }
      const auto now = std::chrono::steady_clock::now();
      if (const auto e = node.last_error(); e != last_error)
        last_error = e, std::fprintf(stderr, "msk-wrapping: %s\n", e.c_str());
      if (!quiet && now - last_print > std::chrono::seconds(1)) {
        last_print = now;
        const auto c = node.counters();
        std::printf("msk-wrapping: %llu frames in, %llu line sets, %llu meshes, %llu dropped, %llu muscle errors\n",
                    static_cast<unsigned long long>(c.frames_in), static_cast<unsigned long long>(c.line_sets_out),
                    static_cast<unsigned long long>(c.meshes_out), static_cast<unsigned long long>(c.meshes_dropped),
                    static_cast<unsigned long long>(c.muscle_errors));
        std::fflush(stdout);
      }
      if (max_frames > 0 && frames >= max_frames) break;
      if (seconds > 0 && now - start > std::chrono::duration<double>(seconds)) break;
    }
    node.wait_idle(std::chrono::seconds(30));
    const auto c = node.counters();
    std::printf("msk-wrapping: done: %llu frames, %llu line sets, %llu meshes, %llu dropped, %llu muscle errors\n",
                static_cast<unsigned long long>(c.frames_in), static_cast<unsigned long long>(c.line_sets_out),
                static_cast<unsigned long long>(c.meshes_out), static_cast<unsigned long long>(c.meshes_dropped),
                static_cast<unsigned long long>(c.muscle_errors));
    for (const auto& [m, w] : worst)
      std::printf(
          "msk-wrapping: %-20s %llu meshes, volume error max %.4f %%, attachment drift max %.3f mm, "
          "penetrating max %d, solve max %.1f ms\n",
          m.c_str(), static_cast<unsigned long long>(w.frames), w.volume, w.drift * 1e3, w.penetrating, w.ms);
    if (series) series->finish();
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-wrapping: %s\n", e.what());
    return 1;
  }
}
