#include "recorder_state.hpp"

#include <spdlog/spdlog.h>

#include <malloc.h>

#include <chrono>
#include <thread>

namespace msk::recorder {
namespace {

/// How long samples gather in the readers between takes while they come in: a millisecond
/// of a fast stream is a batch worth a wake-up (the keep-all readers hold them meanwhile).
constexpr auto kTakePeriod = std::chrono::milliseconds(1);

std::optional<DiskCommand::Kind> command_kind(const std::string& c) {
  using K = DiskCommand::Kind;
  if (c == "start" || c == "resume") return K::resume;
  if (c == "pause") return K::pause;
  if (c == "split") return K::split;
  if (c == "snapshot") return K::snapshot;
  if (c == "stop") return K::stop;
  return std::nullopt;
}

}  // namespace

void share_one_malloc_arena() noexcept { mallopt(M_ARENA_MAX, 1); }

void Recorder::State::bus_loop() {
  auto next_discovery = std::chrono::steady_clock::now();
  const auto note = [](const std::string& n) { spdlog::warn("msk-bag: {}", n); };
  std::vector<SpareBuffer> spares;
  const auto take = [&] {
    queue.take_spares(spares);
    return readers.take_all(spares, [&](std::vector<RecordedSample>& batch) {
      received += batch.size();
      dropped += queue.push(batch);
    });
  };
  while (!stopping) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= next_discovery) {
      const size_t topics_before = readers.topics();
      readers.discover(note);
      if (readers.topics() != topics_before) wake_waiters();  // wait_for_topics
      next_discovery = now + options.discovery_period;
    }
    if (!readers.more_waiting()) readers.wait(std::chrono::milliseconds(20));
    // Samples that came in are taken, then left to gather for a while: woken per sample,
    // this thread and the disk thread it hands each sample to would switch in and out three
    // times per 1 KB frame (more than the frame costs), in turns with the writers.
    if (take() > 0 && !readers.more_waiting()) std::this_thread::sleep_for(kTakePeriod);
    if (control) handle_commands();
    if (status) publish_status();
  }
  // What the readers hold at the stop has reached this recorder (and was acknowledged to its
  // writers): it belongs to the recording.
  take();
  if (status) publish_status();
  bus_done = true;
}

void Recorder::State::handle_commands() {
  while (auto c = control->try_take()) {
    if (!c->data.recorder.empty() && c->data.recorder != options.name) continue;
    const auto kind = command_kind(c->data.command);
    if (!kind) {
      spdlog::warn(
          "msk-bag: recorder/control request {}: unknown command '{}' (start, pause, resume, split, "
          "snapshot, stop)",
          c->data.request_id, c->data.command);
      continue;
    }
    ++commands;
    queue.push(DiskCommand{.kind = *kind, .argument = c->data.argument});
  }
}

void Recorder::State::publish_status() {
  std::optional<std::string> err;
  {
    std::lock_guard lock(mutex);
    err = error;
  }
  const bool degraded = err.has_value() || dropped > 0;
  std::string unmatched;
  for (const auto& t : options.ready_when_matched)
    if (readers.matched_writers(t) == 0) unmatched += (unmatched.empty() ? "" : ", ") + t;
  // Per topic, so a run's driver can tell that everything the stages wrote has arrived.
  std::vector<runtime::StatusFigure> figures;
  for (const auto& [topic, n] : readers.samples_by_topic())
    figures.push_back({.name = topic, .value = static_cast<double>(n), .unit = "samples"});
  status->update({.state = degraded             ? runtime::State::degraded
                           : !unmatched.empty() ? runtime::State::starting
                                                : runtime::State::ready,
                  .frames_in = received,
                  .frames_out = written,
                  .frames_dropped = dropped,
                  .message = err                  ? *err
                             : !unmatched.empty() ? "waiting for writers of " + unmatched
                                                  : std::to_string(readers.topics()) + " topics" +
                                                        (paused ? ", paused" : "") + (window ? ", snapshot mode" : ""),
                  .figures = std::move(figures)});
}

}  // namespace msk::recorder
