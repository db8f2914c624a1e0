// msk-analyze: a trial through the pipeline into a results folder a researcher publishes. It runs
// the pipeline (a deployment file, or one made from a model) losslessly under msk-launch with the
// trial as its source and a recorder of the outputs; or takes a recording of such a run
// (--recording). From the recording it writes the tables (OpenSim's IK and MuscleAnalysis storage
// files, the fibres' lengths and strains), the VTP series, the plots and a JSON summary.
#include "analysis_deployment.hpp"
#include "in_process_run.hpp"
#include "pipeline_run.hpp"
#include "run_summary.hpp"

#include <analysis/plots.hpp>
#include <analysis/recording_analysis.hpp>
#include <fusion/source/inputs.hpp>
#include <io/ik_setup.hpp>
#include <recorder/recording.hpp>
#include <wire/cdr.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <exception>

namespace {

namespace fs = std::filesystem;
using namespace msk;

struct Inputs {
  std::string recording, out = "results", trial;
  std::string c3d, trc, replay, deploy, model, data_root, host, deploy_dir, vendor, cyclone_config, fastdds_config;
  std::vector<std::string> fusion_args;
  std::vector<double> time_range;  // [first, last] s; empty: the IK setup's among fusion_args, else all
  int domain = -1;
  double rate_hz = 0, start_s = 0;
  int timeout_s = 3600;
  uint64_t frames = 0;
  bool no_surfaces = false, no_fibre_series = false, quiet = false, phantom_walk = false, in_process = false;
};

// "[#####.....] 40 % 692/1732 frames, 12 s left" on one line, redrawn.
class ProgressBar {
 public:
  explicit ProgressBar(bool quiet, std::string what) : quiet_(quiet), what_(std::move(what)) {}
  void show(uint64_t done, uint64_t total) {
    if (quiet_ || total == 0 || done_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double f = static_cast<double>(done) / static_cast<double>(total);
    const double spent = std::chrono::duration<double>(now - start_).count();
    const int filled = static_cast<int>(f * 30);
    std::fprintf(stderr, "\r[%s%s] %3.0f %% %llu/%llu %s, %.0f s left ", std::string(size_t(filled), '#').c_str(),
                 std::string(size_t(30 - filled), '.').c_str(), 100 * f, static_cast<unsigned long long>(done),
                 static_cast<unsigned long long>(total), what_.c_str(), f > 0 ? spent * (1 - f) / f : 0.0);
    if (done >= total) std::fprintf(stderr, "\n"), done_ = true;
  }

 private:
  bool quiet_, done_ = false;
  std::string what_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

// The frames the tables keep: --time-range, else the time_range of an IK setup msk-fusion was
// given (OpenSim's IK tool writes only those), else all.
std::optional<std::array<double, 2>> time_range_of(const Inputs& in) {
  if (in.time_range.size() == 2) return std::array<double, 2>{in.time_range[0], in.time_range[1]};
  for (size_t i = 0; i < in.fusion_args.size(); ++i) {
    std::string setup;
    if (in.fusion_args[i] == "--ik-setup" && i + 1 < in.fusion_args.size()) setup = in.fusion_args[i + 1];
    if (in.fusion_args[i].starts_with("--ik-setup=")) setup = in.fusion_args[i].substr(11);
    if (!setup.empty()) return io::read_ik_setup(setup).time_range;
  }
  return std::nullopt;
}

int analyse(const Inputs& in, const nlohmann::json& run = {}) {
  const auto started = std::chrono::steady_clock::now();
  const auto files = recorder::recording_files(in.recording);
  const std::string trial = !in.trial.empty() ? in.trial : fs::path(in.recording).stem().string();
  ProgressBar bar(in.quiet, "messages");
  const auto time_range = time_range_of(in);
  const auto r = analysis::analyse_recording(files, in.out,
                                             {.trial = trial,
                                              .rate_hz = in.rate_hz,
                                              .start_s = in.start_s,
                                              .surfaces = !in.no_surfaces,
                                              .fibres = !in.no_fibre_series,
                                              .time_range = time_range,
                                              .progress = [&](uint64_t d, uint64_t t) { bar.show(d, t); }});
  const auto plots = analysis::write_plots(r.figures, fs::path(in.out) / "plots");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  nlohmann::json settings = run;
  settings["recording"] = in.recording;
  settings["analysis_s"] = seconds;
  if (time_range) settings["time_range_s"] = *time_range;
  analysis::cli::write_summary(fs::path(in.out) / (trial + "_summary.json"), r, plots, settings);
  std::printf("msk-analyze: %zu frames of %zu muscles from %s: %zu tables, %zu series, %zu plots in %s (%.1f s)\n",
              r.tables.frames, r.figures.muscles().size(), in.recording.c_str(), r.tables.files.size(), r.series.size(),
              plots.size(), in.out.c_str(), seconds);
  if (r.tables.missing_cells > 0)
    std::printf("msk-analyze: %zu cells missing (nan): frames a stage did not deliver\n", r.tables.missing_cells);
  for (const auto& p : r.problems) std::printf("msk-analyze: skipped: %s\n", p.c_str());
  return 0;
}

bus::Vendor vendor_of(const std::string& name) {
  return name == "fastdds" ? bus::Vendor::fastdds : bus::Vendor::cyclone;
}

// How msk-analyze joins the deployment's bus: as a process of `host` (the recorder's and the
// source's), with its domain, partition and the default vendor's config of that host.
bus::ParticipantOptions bus_of(const deploy::proto::Deployment& d, const fs::path& deploy_dir, std::string host) {
  if (host.empty() && d.host_size() > 0) host = d.host(0).name();
  bus::ParticipantOptions o{.vendor = vendor_of(d.bus().vendor()), .domain = d.domain(), .name = "msk-analyze"};
  std::string config = o.vendor == bus::Vendor::fastdds ? d.bus().fastdds_config() : d.bus().cyclone_config();
  for (auto at = config.find("${host}"); at != std::string::npos; at = config.find("${host}"))
    config.replace(at, 7, host);
  if (!config.empty()) o.config_file = (deploy_dir / config).string();
  o.partition = d.partition();
  return o;
}

// What the source will send: frames, rate, the first frame's time.
struct TrialInfo {
  uint64_t frames = 0;
  double rate_hz = 0, start_s = 0;
};

// The trial read as the source will read it; a recording's markers counted.
TrialInfo read_trial(const Inputs& in) {
  if (!in.replay.empty()) {
    TrialInfo t;
    recorder::read_recording(recorder::recording_files(in.replay), [&](const recorder::PlaybackSample& s) {
      if (s.stream->topic == "motion/markers") ++t.frames;
      if (s.stream->topic == "motion/marker_set")
        t.rate_hz = cdr::decode<wire::MarkerSet>(std::span<const std::byte>(s.message->data)).frame_rate_hz;
      return true;
    });
    if (t.frames == 0 || !(t.rate_hz > 0))
      throw std::invalid_argument(in.replay + ": no motion/marker_set and motion/markers to play");
    return t;
  }
  const auto trial = fusion::source::load_input({.trc = in.trc, .c3d = in.c3d, .phantom = in.phantom_walk}).trial;
  return {.frames = static_cast<uint64_t>(trial.frame_count()),
          .rate_hz = trial.frame_rate_hz,
          .start_s = trial.times_s.empty() ? 0.0 : trial.times_s.front()};
}

int run_and_analyse(Inputs in) {
  if (in.deploy.empty() == in.model.empty()) throw std::invalid_argument("give --deploy FILE or --model FILE|phantom");
  if (in.in_process && in.model.empty())
    throw std::invalid_argument("--in-process runs the pipeline made from --model (a deployment runs under msk-launch)");
  const fs::path trial_file = !in.c3d.empty()      ? fs::path(in.c3d)
                              : !in.trc.empty()    ? fs::path(in.trc)
                              : !in.replay.empty() ? fs::path(in.replay)
                                                   : fs::path("phantom_walk");
  const auto trial = read_trial(in);
  const auto frames = in.frames > 0 ? std::min<uint64_t>(in.frames, trial.frames) : trial.frames;
  const fs::path run_dir = fs::absolute(fs::path(in.out) / "run");
  fs::create_directories(run_dir);
  const fs::path deploy_dir = !in.deploy_dir.empty() ? fs::path(in.deploy_dir)
                              : !in.deploy.empty()   ? fs::absolute(in.deploy).parent_path()
                                                     : run_dir;
  auto pipeline = !in.deploy.empty()
                      ? analysis::cli::read_deployment_text(in.deploy)
                      : analysis::cli::model_pipeline(
                            {.model = in.model, .data_root = in.data_root, .fusion_args = in.fusion_args});
  if (!in.vendor.empty()) pipeline.mutable_bus()->set_vendor(in.vendor);
  if (!in.cyclone_config.empty()) pipeline.mutable_bus()->set_cyclone_config(fs::absolute(in.cyclone_config).string());
  if (!in.fastdds_config.empty()) pipeline.mutable_bus()->set_fastdds_config(fs::absolute(in.fastdds_config).string());
  const fs::path recording = run_dir / "run.mcap";
  fs::remove(recording);
  pipeline = analysis::cli::anchored(std::move(pipeline), deploy_dir);
  const auto d = analysis::cli::analysis_deployment(
      std::move(pipeline), {.file = trial_file, .phantom_walk = in.phantom_walk, .frames = in.frames}, recording,
      in.domain, in.host);
  // The quick run's stages are this process's nodes: no deployment file, no logs.
  const fs::path file = in.in_process ? fs::path("in process") : run_dir / "analysis.textproto";
  if (!in.in_process) analysis::cli::write_deployment_text(file, d);
  if (!in.quiet)
    std::printf("msk-analyze: %s: %lld frames at %g Hz through %s (lossless, domain %u)%s\n",
                trial_file.filename().c_str(), static_cast<long long>(frames), trial.rate_hz, file.c_str(), d.domain(),
                in.in_process ? "" : ("; logs in " + (run_dir / "logs").string()).c_str());
  std::fflush(stdout);
  ProgressBar bar(in.quiet, "frames");
  const auto counts = in.in_process ? analysis::cli::run_in_process({
                                          .pipeline = {.model = in.model, .data_root = in.data_root,
                                                       .fusion_args = in.fusion_args},
                                          .trial = {.file = trial_file, .phantom_walk = in.phantom_walk,
                                                    .frames = in.frames},
                                          .recording = recording,
                                          .bus = bus_of(d, deploy_dir, in.host),
                                          .timeout = std::chrono::seconds(in.timeout_s),
                                          .progress = [&](uint64_t a, uint64_t b) { bar.show(a, b); }})
                                    : analysis::cli::run_pipeline({.deployment = file,
                                                   .deploy_dir = deploy_dir,
                                                   .log_dir = run_dir / "logs",
                                                   .data_root = in.data_root,
                                                   .bus = bus_of(d, deploy_dir, in.host),
                                                   .frames = frames,
                                                   .surfaces_deformed = analysis::cli::deforms_surfaces(d),
                                                   .timeout = std::chrono::seconds(in.timeout_s),
                                                   .progress = [&](uint64_t a, uint64_t b) { bar.show(a, b); }});
  const double fps = counts.seconds > 0 ? static_cast<double>(counts.sent) / counts.seconds : 0.0;
  std::printf(
      "msk-analyze: %llu frames sent, %llu fused; %zu muscles (%zu with surfaces): %llu %s, %llu fibre sets; "
      "%.1f s (%.1f frames/s), none dropped\n",
      static_cast<unsigned long long>(counts.sent), static_cast<unsigned long long>(counts.fused), counts.muscles,
      counts.muscle_surfaces, static_cast<unsigned long long>(counts.surfaces),
      counts.muscle_surfaces ? "deformed surfaces" : "line sets", static_cast<unsigned long long>(counts.fibre_sets),
      counts.seconds, fps);
  in.recording = recording.string();
  if (in.trial.empty()) in.trial = trial_file.stem().string();
  if (in.rate_hz <= 0) in.rate_hz = trial.rate_hz;
  in.start_s = trial.start_s;
  const nlohmann::json run{{"trial_file", in.phantom_walk ? "phantom walk" : fs::absolute(trial_file).string()},
                           {"deployment", file.string()},
                           {"pipeline", !in.deploy.empty() ? fs::absolute(in.deploy).string() : in.model},
                           {"frames_sent", counts.sent},
                           {"muscles", counts.muscles},
                           {"pipeline_s", counts.seconds},
                           {"frames_per_second", fps}};
  return analyse(in, run);
}

}  // namespace

int main(int argc, char** argv) {
  Inputs in;
  CLI::App app{"msk-analyze: a trial's joint angles, muscle lengths, moment arms and fibre strains as OpenSim tables"};
  auto* recording = app.add_option("--recording", in.recording,
                                   "analyse this recording (MCAP) of a pipeline run instead of running one: model/*, "
                                   "motion/marker_set, motion/joints, muscle/*")
                        ->check(CLI::ExistingFile);
  auto* c3d = app.add_option("--c3d", in.c3d, "the trial: a C3D file")->check(CLI::ExistingFile);
  auto* trc = app.add_option("--trc", in.trc, "the trial: a TRC file")->check(CLI::ExistingFile);
  auto* replay = app.add_option("--replay", in.replay,
                                "the trial: a recording (MCAP) of its motion/marker_set and motion/markers, played "
                                "through the pipeline")
                     ->check(CLI::ExistingFile);
  auto* walk =
      app.add_flag("--phantom-walk", in.phantom_walk, "the trial: the phantom's built-in walk (240 frames, 100 Hz)");
  c3d->excludes(trc)->excludes(recording)->excludes(walk)->excludes(replay);
  trc->excludes(recording)->excludes(walk)->excludes(replay);
  walk->excludes(recording)->excludes(replay);
  replay->excludes(recording);
  app.add_option("--deploy", in.deploy,
                 "the pipeline: a deployment file (its viewer, source and recorder are left out; e.g. "
                 "deploy/demo-real-data.textproto, or one sharded over hosts)")
      ->check(CLI::ExistingFile);
  app.add_option("--model", in.model, "the pipeline made from a model: a bundle, manifest or .osim, or 'phantom'");
  app.add_option("--fusion-arg", in.fusion_args,
                 "with --model: an msk-fusion argument (repeatable, e.g. --fusion-arg=--mapping)");
  app.add_option("--data-root", in.data_root, "${data} of the deployment and a manifest's data root");
  app.add_option("--deploy-dir", in.deploy_dir, "${deploy} (default: the deployment file's folder)");
  app.add_option("--vendor", in.vendor, "the deployment's default vendor: cyclone or fastdds")
      ->check(CLI::IsMember({"cyclone", "fastdds"}));
  app.add_option("--cyclone-config", in.cyclone_config, "the Cyclone DDS config of the deployment's services")
      ->check(CLI::ExistingFile);
  app.add_option("--fastdds-config", in.fastdds_config, "the Fast DDS profiles of the deployment's services")
      ->check(CLI::ExistingFile);
  app.add_option("--domain", in.domain, "run on this DDS domain (default: the deployment's)");
  app.add_option("--host", in.host, "the host the trial's source and the recorder run on (default: the first)");
  app.add_option("--frames", in.frames, "only the trial's first this many frames (0: all)");
  app.add_option("--time-range", in.time_range,
                 "the tables keep the frames from T0 to T1 s (default: the time_range of an --ik-setup given to "
                 "msk-fusion, as OpenSim's IK tool; else every frame)")
      ->expected(2);
  app.add_option("--timeout", in.timeout_s, "give up after this many seconds")->capture_default_str();
  app.add_option("--out", in.out, "results folder")->capture_default_str();
  app.add_option("--trial", in.trial, "the files' name stem (default: the recording's)");
  app.add_option("--rate", in.rate_hz, "frames per second (default: the recorded marker set's)");
  app.add_flag("--no-surfaces", in.no_surfaces, "do not write the deformed surfaces' VTP series");
  app.add_flag("--no-fibre-series", in.no_fibre_series, "do not write the fibres' VTP series");
  app.add_flag("--in-process", in.in_process,
               "with --model: run the stages as nodes of this process (a quick run, no launcher; the same "
               "nodes, so the same tables)");
  app.add_flag("--quiet", in.quiet, "no progress bar");
  CLI11_PARSE(app, argc, argv);
  try {
    if (in.recording.empty() && in.c3d.empty() && in.trc.empty() && in.replay.empty() && !in.phantom_walk)
      throw std::invalid_argument(
          "give a trial (--c3d, --trc, --replay or --phantom-walk) and a pipeline, or --recording");
    return in.recording.empty() ? run_and_analyse(in) : analyse(in);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-analyze: %s\n", e.what());
    return 1;
  }
}
