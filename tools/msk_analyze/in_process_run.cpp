#include "in_process_run.hpp"

#include <fusion/source/inputs.hpp>
#include <fusion/source/motion_source.hpp>
#include <model_bus/model_bus.hpp>
#include <model/phantom.hpp>
#include <model_sources/model_source.hpp>
#include <fibres_node/fibres_node.hpp>
#include <fusion_node/fusion_flags.hpp>
#include <fusion_node/fusion_node.hpp>
#include <recorder_node/recorder_node.hpp>
#include <scaling_node/scaling_node.hpp>
#include <wrapping_node/wrapping_node.hpp>
#include <scaling/phantom_patient.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

namespace msk::analysis::cli {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::seconds kMatchTimeout{120};

// What a stage has put out and dropped, as its own thread last saw it.
struct StageCounts {
  uint64_t out = 0, dropped = 0;
};

// Wakes the run's thread whenever a stage or the source moved on.
class Progress {
 public:
  void notify() {
    { std::lock_guard lock(mutex_); }
    changed_.notify_all();
  }
  void wait(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, timeout);
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
};

// A node spun on its own thread until stopped; its counters read on that thread (nodes are
// not safe to read from another) and published here.
class StageThread {
 public:
  template <class Spin, class Count>
  StageThread(Progress& progress, Spin spin, Count count)
      : thread_([this, &progress, spin, count] {
          try {
            while (!stop_) {
              spin(std::chrono::milliseconds(50));
              const StageCounts c = count();
              out_ = c.out, dropped_ = c.dropped;
              progress.notify();
            }
          } catch (...) {
            error_ = std::current_exception();
            failed_ = true;
            progress.notify();
          }
        }) {}
  ~StageThread() { stop(); }
  StageThread(const StageThread&) = delete;
  StageThread& operator=(const StageThread&) = delete;

  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  StageCounts counts() const { return {out_, dropped_}; }
  /// Rethrows what ended the thread early.
  void check() const {
    if (failed_) std::rethrow_exception(error_);
  }

 private:
  std::atomic<bool> stop_{false}, failed_{false};
  std::atomic<uint64_t> out_{0}, dropped_{0};
  std::exception_ptr error_;
  std::thread thread_;
};

bus::ParticipantOptions participant(const InProcessRun& run, const char* name) {
  bus::ParticipantOptions o = run.bus;
  o.name = name;
  o.streams.mode = bus::StreamMode::lossless;
  return o;
}

fusion::FusionNodeOptions fusion_options(const std::vector<std::string>& args) {
  CLI::App app{"msk-fusion"};
  fusion::FusionFlags flags;
  flags.add_to(app);
  try {
    app.parse(std::vector<std::string>(args.rbegin(), args.rend()));
  } catch (const CLI::ParseError& e) {
    throw std::invalid_argument(std::string("--fusion-arg: ") + e.what());
  }
  return flags.node_options();
}

// The model published as the launched pipeline's first service publishes it: the phantom
// scaled to the phantom patient (msk-scaling --phantom --phantom-patient), else the file
// (msk-model publish). Kept alive for the run: the model topics are transient-local.
class PublishedModel {
 public:
  PublishedModel(const bus::Participant& p, const ModelPipeline& pipeline) {
    if (pipeline.model == "phantom") {
      auto atlas = model::make_phantom_model();
      const auto patient = scaling::phantom_patient_landmarks(atlas, scaling::phantom_patient_truth(atlas));
      scaling_.emplace(p, std::move(atlas), scaling::ScalingOptions{});
      model_ = scaling_->rescale(patient, scaling::Method::laplacian).model;
    } else {
      const std::filesystem::path file(pipeline.model);
      model_ = msk::cli::load_model(
          {.path = file, .data_root = pipeline.data_root, .osim = file.extension() == ".osim" ? file : ""});
      publisher_.emplace(p);
      publisher_->publish(model_);
    }
  }
  const model::PatientModel& model() const { return model_; }

 private:
  std::optional<scaling::ScalingNode> scaling_;
  std::optional<model::ModelPublisher> publisher_;
  model::PatientModel model_;
};

template <class Ready>
void wait_matched(const char* what, Ready ready) {
  if (!ready()) throw std::runtime_error(std::string("in-process run: ") + what + " did not match in 2 minutes");
}

// Every reader has matched its writer before the first frame: a volatile reader misses what
// was written before. The recorder's readers: one writer per recorded topic (the model's five).
void wait_for_links(const fusion::source::MotionSource& source, const fusion::FusionNode& fusion,
                    const wrapping::WrappingNode& wrapping, const fibres::FibresNode* fibres,
                    const recorder::Recorder& recorder, Progress& progress) {
  const size_t recorded_writers = 10 + (fibres ? 1 : 0);
  wait_matched("fusion and the trial's source", [&] { return source.wait_for_subscribers(1, kMatchTimeout); });
  wait_matched("wrapping and the recorder with fusion", [&] { return fusion.wait_for_subscribers(2, kMatchTimeout); });
  wait_matched("wrapping with fusion", [&] { return wrapping.wait_for_sources(1, kMatchTimeout); });
  if (fibres) wait_matched("fibres with wrapping", [&] { return fibres->wait_for_sources(1, kMatchTimeout); });
  wait_matched("the recorder with every stage", [&] {
    const auto until = Clock::now() + kMatchTimeout;
    while (recorder.counters().matched_writers < recorded_writers)
      if (Clock::now() > until) return false;
      else progress.wait(std::chrono::milliseconds(20));
    return true;
  });
}

// Waits until the recorder has taken every sample the stages wrote, then closes the recording.
void close_recording(recorder::Recorder& recorder, const std::map<std::string, uint64_t>& written,
                     Clock::time_point deadline, Progress& progress) {
  for (std::string short_of; !(short_of = recording_short_of(recorder.counters().samples_by_topic, written)).empty();)
    if (Clock::now() > deadline)
      throw std::runtime_error("the recorder did not receive every sample written (" + short_of + ")");
    else
      progress.wait(std::chrono::milliseconds(20));
  recorder.stop();
  if (const auto e = recorder.error()) throw std::runtime_error("the recording failed: " + *e);
}

}  // namespace

PipelineCounts run_in_process(const InProcessRun& run) {
  const auto& trial = run.trial;
  if (!trial.phantom_walk && trial.file.extension() == ".mcap")
    throw std::invalid_argument("--in-process plays a C3D or TRC file or the phantom's walk; a recording (" +
                                trial.file.string() + ") is played through the launcher");
  const bool lines_only = analysis::cli::lines_only(run.pipeline);
  auto fusion_opts = fusion_options(run.pipeline.fusion_args);
  const std::string file = trial.file.string();
  auto input = fusion::source::load_input({.trc = file.ends_with(".trc") ? file : "",
                                           .c3d = file.ends_with(".c3d") ? file : "",
                                           .phantom = trial.phantom_walk});
  const uint64_t frames =
      trial.frames > 0 ? std::min<uint64_t>(trial.frames, input.trial.frame_count()) : input.trial.frame_count();

  bus::Participant recorder_p(participant(run, "analysis-recorder")), model_p(participant(run, "model")),
      fusion_p(participant(run, "fusion")), wrapping_p(participant(run, "wrapping")),
      fibres_p(participant(run, "fibres")), source_p(participant(run, "analysis-source"));
  recorder::Recorder recorder(recorder_p, {.name = "analysis",
                                           .topics = {.topics = recorded_topics()},
                                           .bag = {.path = run.recording},
                                           .control = false,
                                           .publish_status = false});
  const PublishedModel published(model_p, run.pipeline);
  PipelineCounts c{.muscles = published.model().muscles.size()};
  const auto& muscles = published.model().muscles;
  if (!lines_only)
    c.muscle_surfaces = static_cast<size_t>(std::count_if(
        muscles.begin(), muscles.end(), [&](const auto& m) { return published.model().find_mesh(m.mesh_part); }));
  if (c.muscles == 0) throw std::invalid_argument("model " + run.pipeline.model + ": no muscles to analyse");
  fusion::FusionNode fusion(fusion_p, std::move(fusion_opts));
  wrapping::WrappingNode wrapping(wrapping_p, {.deform = !lines_only, .surface_derivatives = !lines_only});
  std::optional<fibres::FibresNode> fibres;
  if (!lines_only) fibres.emplace(fibres_p, fibres::FibresNodeOptions{});

  Progress progress;
  std::vector<std::unique_ptr<StageThread>> stages;
  stages.push_back(std::make_unique<StageThread>(
      progress, [&](auto t) { fusion.spin_once(t); },
      [&] { return StageCounts{fusion.counters().frames_out, fusion.counters().frames_dropped}; }));
  stages.push_back(std::make_unique<StageThread>(
      progress, [&](auto t) { wrapping.spin_once(t); },
      [&] {
        const auto c = wrapping.counters();
        return StageCounts{lines_only ? c.line_sets_out : c.meshes_out, c.meshes_dropped};
      }));
  if (fibres)
    stages.push_back(std::make_unique<StageThread>(
        progress, [&](auto t) { fibres->spin_once(t); },
        [&] { return StageCounts{fibres->counters().fibre_sets_out, fibres->counters().dropped}; }));

  fusion::source::MotionSource source(source_p, std::move(input.trial),
                                      {.subject = input.subject, .source = input.source, .fast = true});
  wait_for_links(source, fusion, wrapping, fibres ? &*fibres : nullptr, recorder, progress);

  std::atomic<bool> sent{false};
  std::exception_ptr source_error;
  std::thread streaming([&] {
    try {
      source.stream({.schedule = {.end_frame = static_cast<int64_t>(frames)}});
    } catch (...) {
      source_error = std::current_exception();
    }
    sent = true;
    progress.notify();
  });
  struct Join {
    std::thread& t;
    ~Join() {
      if (t.joinable()) t.join();
    }
  } join{streaming};

  const auto started = Clock::now(), deadline = started + run.timeout;
  for (;;) {
    progress.wait(std::chrono::milliseconds(200));
    for (const auto& s : stages) s->check();
    if (sent && source_error) std::rethrow_exception(source_error);
    const auto f = stages[0]->counts(), w = stages[1]->counts();
    const auto b = fibres ? stages[2]->counts() : StageCounts{};
    c.sent = sent ? frames : 0, c.fused = f.out, c.surfaces = w.out, c.fibre_sets = b.out;
    c.dropped = f.dropped + w.dropped + b.dropped;
    if (c.dropped > 0) throw std::runtime_error(std::to_string(c.dropped) + " frames dropped in a lossless run");
    const uint64_t through = frames_through(c, fibres.has_value());
    if (run.progress) run.progress(std::min(through, frames), frames);
    if (sent && c.fused >= frames && through >= frames) break;
    if (Clock::now() > deadline) throw std::runtime_error("the in-process pipeline did not finish in time");
  }
  c.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  for (auto& s : stages) s->stop();
  close_recording(recorder, samples_written(c, !lines_only), deadline, progress);
  return c;
}

}  // namespace msk::analysis::cli
