// msk-bag record: the recorder until SIGINT/SIGTERM, --seconds, --max-messages or a "stop" command.
#include "verbs.hpp"

#include <recorder_node/recorder_node.hpp>

#include <mcap/records.hpp>

#include <cstdio>
#include <memory>
#include <thread>

namespace msk::recorder::cli {
namespace {

struct RecordFlags {
  BusFlags bus;
  TopicFlags topics;
  std::string output = "recording.mcap", compression = "zstd", name = "msk-bag";
  std::vector<std::string> ready_when_matched;
  int level = 1;
  uint64_t chunk_size = 4u << 20, max_messages = 0;
  double split_mb = 0, split_seconds = 0, snapshot_seconds = 0, seconds = 0;
  bool paused = false, fsync = false, quiet = false, foxglove_scene = false;
};

int run_record(const RecordFlags& f) {
  bus::Participant participant(f.bus.participant(f.name));
  Recorder recorder(
      participant, RecorderOptions{
                       .name = f.name,
                       .topics = f.topics.selection,
                       .bag = {.path = f.output,
                               .compression = mcap::compression_from_name(f.compression == "none" ? "" : f.compression),
                               .compression_level = f.level,
                               .chunk_size = f.chunk_size,
                               .split_bytes = static_cast<uint64_t>(f.split_mb * 1e6),
                               .split_duration = std::chrono::nanoseconds(static_cast<int64_t>(f.split_seconds * 1e9)),
                               .fsync_chunks = f.fsync,
                               .foxglove_scene = f.foxglove_scene},
                       .snapshot_window = std::chrono::nanoseconds(static_cast<int64_t>(f.snapshot_seconds * 1e9)),
                       .start_paused = f.paused,
                       .ready_when_matched = f.ready_when_matched,
                   });
  std::printf(
      "msk-bag: recording %s on domain %u (%s) to %s%s\n",
      f.topics.selection.topics.empty() && f.topics.selection.regexes.empty() ? "every topic" : "the selected topics",
      participant.options().domain, std::string(bus::to_string(participant.vendor())).c_str(), f.output.c_str(),
      f.snapshot_seconds > 0 ? " (snapshot mode: files only on a snapshot command)" : "");
  std::fflush(stdout);
  const auto start = std::chrono::steady_clock::now();
  uint64_t last_topics = 0;
  for (;;) {
    const RecorderCounters c = recorder.counters();
    if (c.topics != last_topics && !f.quiet) {
      std::printf("msk-bag: recording %llu topics\n", static_cast<unsigned long long>(c.topics));
      std::fflush(stdout);
      last_topics = c.topics;
    }
    if (g_stop || c.stopped || (f.max_messages > 0 && c.written >= f.max_messages)) break;
    if (f.seconds > 0 && std::chrono::steady_clock::now() - start >= std::chrono::duration<double>(f.seconds)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  recorder.stop();
  const RecorderCounters c = recorder.counters();
  std::printf(
      "msk-bag: %llu samples received, %llu written, %llu dropped, %llu skipped while paused, %llu topics, "
      "%llu streams, %.3f MB on disk\n",
      static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.written),
      static_cast<unsigned long long>(c.dropped), static_cast<unsigned long long>(c.skipped_paused),
      static_cast<unsigned long long>(c.topics), static_cast<unsigned long long>(c.streams),
      static_cast<double>(c.bytes_on_disk) * 1e-6);
  if (f.foxglove_scene)
    std::printf("msk-bag: %llu scene messages, %llu samples without a scene\n",
                static_cast<unsigned long long>(c.scene_messages), static_cast<unsigned long long>(c.scene_failures));
  for (const auto& file : recorder.files()) std::printf("msk-bag: wrote %s\n", file.string().c_str());
  if (const auto e = recorder.error()) {
    std::fprintf(stderr, "msk-bag: error: %s\n", e->c_str());
    return 1;
  }
  return c.dropped > 0 ? 3 : 0;
}

}  // namespace

Verb add_record(CLI::App& app) {
  auto flags = std::make_shared<RecordFlags>();
  CLI::App* sub = app.add_subcommand("record", "record topics of a domain to an MCAP file");
  flags->bus.add_to(*sub);
  flags->topics.add_to(*sub);
  sub->add_option("-o,--output", flags->output, "the (first) file; split files are <stem>_1.mcap, ...");
  sub->add_option("--compression", flags->compression, "chunk compression: none, lz4 or zstd")
      ->check(CLI::IsMember({"none", "lz4", "zstd"}));
  sub->add_option("--level", flags->level, "compression level (zstd 1..19; lz4 0 fast, >0 high compression)");
  sub->add_option("--chunk-size", flags->chunk_size, "uncompressed bytes per chunk")
      ->check(CLI::Range(1024ull, 1ull << 30));
  sub->add_option("--split-size", flags->split_mb, "start a new file past this many MB")->check(CLI::NonNegativeNumber);
  sub->add_option("--split-duration", flags->split_seconds, "start a new file every this many seconds")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--snapshot", flags->snapshot_seconds,
                  "snapshot mode: keep the last S seconds in memory, write them on a 'snapshot' command")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--paused", flags->paused, "start paused (a 'start' or 'resume' command begins recording)");
  sub->add_flag("--fsync", flags->fsync, "fdatasync every chunk");
  sub->add_flag("--foxglove-scene", flags->foxglove_scene,
                "also write Foxglove's 3D scene made from the samples (foxglove/scene, foxglove/transforms, "
                "foxglove/series)");
  sub->add_option("--name", flags->name, "the recorder's name on recorder/control");
  sub->add_option("--ready-when-matched", flags->ready_when_matched,
                  "the status says starting until this topic's reader has matched a writer (repeatable; a "
                  "deployment starts a source after the recorder so)");
  sub->add_option("--seconds", flags->seconds, "stop after this long (default: until SIGINT or 'stop')");
  sub->add_option("--max-messages", flags->max_messages, "stop after this many samples");
  sub->add_flag("--quiet", flags->quiet, "print only the summary");
  return {sub, [flags] { return run_record(*flags); }};
}

}  // namespace msk::recorder::cli
