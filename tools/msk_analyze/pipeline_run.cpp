#include "pipeline_run.hpp"

#include "node/status_monitor.hpp"

#include <bus/topics.hpp>
#include <bus/writer.hpp>
#include <model_bus/model_bus.hpp>
#include <process/child_process.hpp>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <thread>
#include <utility>

namespace msk::analysis::cli {
namespace {

using Clock = std::chrono::steady_clock;

// The instances of a service: its own row, or its shards' ("wrapping-1", ...); hot standbys
// compute but do not publish, so they are not counted.
bool instance_of(const launch::Row& r, const std::string& service) {
  if (r.role == "standby") return false;
  if (r.service == service) return true;
  if (r.service.rfind(service + "-", 0) != 0) return false;
  const auto rest = r.service.substr(service.size() + 1);
  return !rest.empty() && rest.find_first_not_of("0123456789") == std::string::npos;
}

struct Totals {
  uint64_t in = 0, out = 0, dropped = 0;
  std::string process;  // the supervisor's state of the (first) instance
};

Totals totals(const std::vector<launch::Row>& rows, const std::string& service) {
  Totals t;
  for (const auto& r : rows)
    if (instance_of(r, service)) {
      t.in += r.frames_in, t.out += r.frames_out, t.dropped += r.frames_dropped;
      if (t.process.empty()) t.process = r.process;
    }
  return t;
}

std::filesystem::path launcher_program() {
  auto beside = std::filesystem::path(process::self_executable()).parent_path() / "msk-launch";
  if (std::filesystem::exists(beside)) return beside;
#ifdef MSK_BUILD_BIN_DIR
  if (auto built = std::filesystem::path(MSK_BUILD_BIN_DIR) / "msk-launch"; std::filesystem::exists(built))
    return built;
#endif
  if (auto found = process::find_program("msk-launch")) return *found;
  throw std::runtime_error("msk-launch is neither beside msk-analyze nor on PATH");
}

void stop_recorder(const bus::Participant& participant) {
  bus::Writer<wire::RecorderCommand> control(participant, bus::topics::recorder_control,
                                             bus::keep_all(bus::qos_for(bus::QosProfile::stream)));
  if (!control.wait_for_matched(1, std::chrono::seconds(30)))
    throw std::runtime_error("the analysis recorder does not listen on " + std::string(bus::topics::recorder_control));
  control.write({.recorder = "analysis", .request_id = 1, .command = "stop", .argument = ""});
  control.wait_for_acknowledgments(std::chrono::seconds(5));
}

// The recorder's samples per topic, from its status figures.
std::map<std::string, uint64_t> recorded_samples(const std::vector<launch::Row>& rows) {
  std::map<std::string, uint64_t> got;
  const auto r = std::find_if(rows.begin(), rows.end(), [](const auto& r) { return r.service == "analysis-recorder"; });
  if (r != rows.end())
    for (const auto& f : r->figures) got[f.name] = static_cast<uint64_t>(f.value);
  return got;
}

}  // namespace

uint64_t frames_through(const PipelineCounts& c, bool fibres_run) {
  const uint64_t per_frame = c.muscle_surfaces > 0 ? c.muscle_surfaces : c.muscles;
  const uint64_t through = fibres_run && c.muscle_surfaces > 0 ? std::min(c.surfaces, c.fibre_sets) : c.surfaces;
  return per_frame ? through / per_frame : 0;
}

std::map<std::string, uint64_t> samples_written(const PipelineCounts& c, bool surfaces_deformed) {
  std::map<std::string, uint64_t> written{
      {"motion/regions", c.fused}, {"motion/joints", c.fused}, {"muscle/lines", c.fused * c.muscles}};
  if (surfaces_deformed) written["muscle/mesh"] = c.surfaces;
  if (c.fibre_sets > 0) written["muscle/fibres"] = c.fibre_sets;
  return written;
}

std::string recording_short_of(const std::map<std::string, uint64_t>& recorded,
                               const std::map<std::string, uint64_t>& written) {
  for (const auto& [topic, n] : written) {
    const auto it = recorded.find(topic);
    const uint64_t got = it == recorded.end() ? 0 : it->second;
    if (got < n) return topic + ": " + std::to_string(got) + " of " + std::to_string(n);
  }
  return {};
}

PipelineCounts run_pipeline(const PipelineRun& run) {
  std::filesystem::create_directories(run.log_dir);
  std::vector<std::string> args{"run",       run.deployment.string(), "--deploy-dir", run.deploy_dir.string(),
                                "--log-dir", run.log_dir.string(),    "--quiet"};
  if (!run.data_root.empty()) args.insert(args.end(), {"--data-root", run.data_root});
  process::ChildProcess launcher({.program = launcher_program().string(),
                                  .args = args,
                                  .out = process::ChildStdout::log_file,
                                  .log_file = (run.log_dir / "launch.log").string()});
  const std::string logs = "; logs in " + run.log_dir.string();
  bus::Participant participant(run.bus);
  launch::StatusMonitor monitor(participant);
  model::ModelAssembler model(participant);
  PipelineCounts c;
  const auto deadline = Clock::now() + run.timeout;
  std::optional<Clock::time_point> first;
  auto last_advance = Clock::now();
  uint64_t last_done = 0;
  for (;;) {
    if (launcher.wait(std::chrono::milliseconds(0)))
      throw std::runtime_error("msk-launch exited before every frame was through" + logs);
    if (Clock::now() > deadline) throw std::runtime_error("the pipeline did not finish in time" + logs);
    monitor.spin(std::chrono::milliseconds(200));
    if (c.muscles == 0)
      if (auto m = model.poll()) {
        c.muscles = m->muscles.size();
        c.muscle_surfaces = static_cast<size_t>(std::count_if(
            m->muscles.begin(), m->muscles.end(), [&](const auto& mu) { return m->find_mesh(mu.mesh_part); }));
      }
    const auto rows = monitor.rows();
    const auto source = totals(rows, "analysis-source"), fusion = totals(rows, "fusion"),
               wrapping = totals(rows, "wrapping"), fibres = totals(rows, "fibres");
    // A finite source's own last status can be lost: status is best effort, and a player
    // plays a recording in milliseconds and exits. Its supervisor's "done" (republished every
    // second) and the frames fusion took say as much. A player also counts the marker set.
    c.sent = std::min(std::max(source.out, fusion.in), run.frames), c.fused = fusion.out, c.surfaces = wrapping.out,
    c.fibre_sets = fibres.out;
    c.dropped = fusion.dropped + wrapping.dropped + fibres.dropped;
    if (c.sent > 0 && !first) first = last_advance = Clock::now();
    const bool fibres_run =
        std::any_of(rows.begin(), rows.end(), [](const auto& r) { return instance_of(r, "fibres"); });
    const uint64_t done = frames_through(c, fibres_run);
    if (run.progress) run.progress(std::min(done, run.frames), run.frames);
    if (done != last_done) last_done = done, last_advance = Clock::now();
    if (first && Clock::now() - last_advance > std::chrono::minutes(5))
      throw std::runtime_error("no frame through every stage for 5 minutes (" + std::to_string(done) + " of " +
                               std::to_string(run.frames) + ")" + logs);
    if (source.process == "done" && c.muscles > 0 && c.fused >= run.frames && done >= run.frames) break;
    if (c.dropped > 0) throw std::runtime_error(std::to_string(c.dropped) + " frames dropped in a lossless run" + logs);
  }
  c.seconds = first ? std::chrono::duration<double>(Clock::now() - *first).count() : 0;
  const auto written = samples_written(c, run.surfaces_deformed);
  const auto recorder_deadline = Clock::now() + std::chrono::seconds(120);
  for (std::string short_of; !(short_of = recording_short_of(recorded_samples(monitor.rows()), written)).empty();) {
    if (Clock::now() > recorder_deadline)
      throw std::runtime_error("the analysis recorder did not receive every sample written (" + std::move(short_of) +
                               ")" + logs);
    monitor.spin(std::chrono::milliseconds(200));
  }
  stop_recorder(participant);
  while (totals(monitor.rows(), "analysis-recorder").process != "done") {
    if (Clock::now() > recorder_deadline) throw std::runtime_error("the analysis recorder did not finish" + logs);
    monitor.spin(std::chrono::milliseconds(200));
  }
  launcher.terminate(std::chrono::seconds(30));
  return c;
}

}  // namespace msk::analysis::cli
