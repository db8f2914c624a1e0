// msk-bag play: a recording back onto a domain.
#include "verbs.hpp"

#include <recorder_node/player.hpp>

#include <recorder/recording.hpp>

#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

namespace msk::recorder::cli {
namespace {

struct PlayFlags {
  BusFlags bus;
  TopicFlags topics;
  std::string input;
  std::vector<std::string> remap;
  double rate = 1, start = 0, end = -1, wait_readers = 0, hold = 0, settle = 0;
  size_t readers = 1;
  bool fast = false, loop = false;
};

std::map<std::string, std::string> parse_remaps(const std::vector<std::string>& remaps) {
  std::map<std::string, std::string> out;
  for (const auto& r : remaps) {
    const auto sep = r.find(":=");
    if (sep == std::string::npos || sep == 0 || sep + 2 == r.size())
      throw RecorderError("--remap '" + r + "': expected FROM:=TO");
    out[r.substr(0, sep)] = r.substr(sep + 2);
  }
  return out;
}

// The player's status on status/services ("player"), from a participant of its own (the
// player's writers are untyped, and a recording may hold status samples too), refreshed
// from a thread of its own while the player blocks.
class PlayerStatus {
 public:
  explicit PlayerStatus(const bus::ParticipantOptions& options)
      : participant_(with_name(options)), status_(participant_, "player") {
    set({.state = runtime::State::ready, .message = "playing"});
    ticker_ = std::jthread([this](const std::stop_token& stop) {
      while (!stop.stop_requested()) {
        status_.update(current());
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    });
  }
  ~PlayerStatus() {
    ticker_ = {};
    status_.update(current());  // the final report, before the state turns to stopping
    status_.stop();
  }
  void set(runtime::StatusReport r) {
    std::lock_guard lock(mutex_);
    report_ = std::move(r);
  }

 private:
  static bus::ParticipantOptions with_name(bus::ParticipantOptions o) {
    o.name += "-status";
    return o;
  }
  runtime::StatusReport current() const {
    std::lock_guard lock(mutex_);
    return report_;
  }
  bus::Participant participant_;
  runtime::StatusPublisher status_;
  mutable std::mutex mutex_;
  runtime::StatusReport report_;
  std::jthread ticker_;
};

int run_play(const PlayFlags& f) {
  bus::Participant participant(f.bus.participant("msk-bag-play"));
  PlayerStatus status(participant.options());
  PlayOptions options{
      .rate = f.rate,
      .as_fast_as_possible = f.fast,
      .loop = f.loop,
      .start_offset = std::chrono::nanoseconds(static_cast<int64_t>(f.start * 1e9)),
      .topics = f.topics.selection,
      .remap = parse_remaps(f.remap),
      .wait_for_readers = std::chrono::milliseconds(static_cast<int64_t>(f.wait_readers * 1e3)),
      .readers = f.readers,
      .settle = std::chrono::milliseconds(static_cast<int64_t>(f.settle * 1e3)),
  };
  if (f.end >= 0) options.end_offset = std::chrono::nanoseconds(static_cast<int64_t>(f.end * 1e9));
  Player player(participant, recording_files(f.input), options);
  std::printf("msk-bag: playing %s on domain %u (%s)\n", f.input.c_str(), participant.options().domain,
              std::string(bus::to_string(participant.vendor())).c_str());
  std::fflush(stdout);
  const PlayReport r = player.play(&g_stop);
  status.set(
      {.state = r.bad_samples > 0 ? runtime::State::degraded : runtime::State::ready,
       .frames_out = r.published,
       .bad_samples = r.bad_samples,
       .message = "played " + std::to_string(r.published) + " samples, " + std::to_string(r.loops) + " pass(es)"});
  std::printf(
      "msk-bag: published %llu samples (%llu transient-local first) through %llu writers in %.3f s, %llu "
      "pass(es); timing error p50 %.3f ms, p99 %.3f ms, max %.3f ms\n",
      static_cast<unsigned long long>(r.published), static_cast<unsigned long long>(r.transient_local_first),
      static_cast<unsigned long long>(r.writers), r.seconds, static_cast<unsigned long long>(r.loops),
      r.timing_error_p50_ns * 1e-6, r.timing_error_p99_ns * 1e-6, r.timing_error_max_ns * 1e-6);
  if (r.unmatched_writers > 0)
    std::printf("msk-bag: %llu writers had no reader when playing began\n",
                static_cast<unsigned long long>(r.unmatched_writers));
  if (r.bad_samples > 0)
    std::fprintf(stderr, "msk-bag: %llu recorded samples refused by the bus and skipped; the first: %s\n",
                 static_cast<unsigned long long>(r.bad_samples), r.first_bad_sample.c_str());
  std::fflush(stdout);
  // Transient-local samples reach late joiners only while their writer lives.
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(f.hold);
  while (!g_stop && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  return 0;
}

}  // namespace

Verb add_play(CLI::App& app) {
  auto flags = std::make_shared<PlayFlags>();
  CLI::App* sub = app.add_subcommand("play", "publish a recording back onto a domain");
  flags->bus.add_to(*sub);
  flags->topics.add_to(*sub);
  sub->add_option("input", flags->input, "the recording's (first) file")->required();
  sub->add_option("--rate", flags->rate, "playback rate (2: twice as fast)")->check(CLI::PositiveNumber);
  sub->add_flag("--fast", flags->fast, "as fast as possible, no waiting between samples");
  sub->add_flag("--loop", flags->loop, "play again from the start until SIGINT");
  sub->add_option("--start", flags->start, "skip the first S seconds")->check(CLI::NonNegativeNumber);
  sub->add_option("--end", flags->end, "stop S seconds after the recording's start");
  sub->add_option("--remap", flags->remap, "publish topic FROM on TO: FROM:=TO (repeatable)");
  sub->add_option("--wait-readers", flags->wait_readers,
                  "wait up to S seconds for every writer to match --readers readers before playing");
  sub->add_option("--readers", flags->readers, "readers each writer waits for (with --wait-readers)");
  sub->add_option("--settle", flags->settle,
                  "then wait S seconds more before playing, so the stages behind those readers match too")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--hold", flags->hold,
                  "stay on the bus S seconds after the end, so late joiners still get the transient-local samples");
  return {sub, [flags] { return run_play(*flags); }};
}

}  // namespace msk::recorder::cli
