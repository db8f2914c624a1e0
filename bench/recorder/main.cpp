// msk-bench-recorder: what recording and replay cost (the recorder, services/recorder).
//   disk      sequential write bandwidth of the disk the recordings go to (write(2) of 4 MiB
//             blocks, then fdatasync; the best of --disk-repeats runs): the peer of every
//             uncompressed recording throughput
//   record    payload MB/s and messages/s of ~540 KB DeformedMesh and ~1 KB MarkerFrame
//             samples, uncompressed and zstd 1, through the BagWriter alone and through the
//             bus (bus::Writer, reliable keep-all -> Recorder in another participant of this
//             process); every figure includes closing the file and an fdatasync
//   replay    a 200 Hz MarkerFrame recording played at rate 1 onto the bus: the Player's
//             timing error (target p99 <= 1 ms) and the gap error a reader sees; run
//             first, in a child process (the player's process is not the recorder's)
//   --quick   small disk probe and counts, a few seconds in all (CI's correctness run)
// Results are JSON lines on stdout; diagnostics go to stderr.
#include "config.hpp"
#include "disk.hpp"
#include "record_bench.hpp"
#include "replay_bench.hpp"
#include "stats.hpp"

#include <bus/vendor.hpp>

#include <CLI/CLI.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <stdexcept>

#ifndef MSK_BENCH_DEPLOY_DIR
#define MSK_BENCH_DEPLOY_DIR "deploy"
#endif

namespace {

/// Runs `part`; an exception is logged and clears `ok`, so the other parts still run.
template <typename F>
void guarded(const char* what, bool& ok, F&& part) {
  try {
    part();
  } catch (const std::exception& e) {
    bench::log("%s failed: %s", what, e.what());
    ok = false;
  }
}

/// Probes the disk `c.disk_repeats` times and prints one line: the best synced bandwidth
/// (the disk's capability, the peer of the recordings), with the slowest and the median.
double run_disk_bench(const bench::RecorderBenchConfig& c) {
  std::vector<double> synced, unsynced;
  bench::DiskFigures f;
  for (int i = 0; i < std::max(c.disk_repeats, 1); ++i) {
    f = bench::measure_sequential_write(c.dir, c.disk_mb << 20);
    synced.push_back(f.mb_per_s(f.seconds));
    unsynced.push_back(f.mb_per_s(f.unsynced_seconds));
  }
  const double best = *std::max_element(synced.begin(), synced.end());
  bench::recorder_line("disk_seq_write_MBps")
      .add("value", best)
      .add("unit", "MB/s")
      .add("stat", "max")
      .add("synced", true)
      .add("runs", static_cast<uint64_t>(synced.size()))
      .add("min_MBps", *std::min_element(synced.begin(), synced.end()))
      .add("median_MBps", bench::median(synced))
      .add("unsynced_max_MBps", *std::max_element(unsynced.begin(), unsynced.end()))
      .add("bytes", f.bytes)
      .add("block_bytes", static_cast<uint64_t>(4u << 20))
      .add("dir", c.dir.parent_path().string())
      .add("note",
           "per run: write(2) of 4 MiB blocks of random bytes to a new file, then one fdatasync; value is "
           "the fastest run")
      .emit();
  return best;
}

/// Applies --quick to the counts not given on the command line.
void make_quick(bench::RecorderBenchConfig& c, const CLI::App& app) {
  auto unless_given = [&](const char* option, uint64_t& field, uint64_t value) {
    if (app.count(option) == 0) field = value;
  };
  unless_given("--disk-mb", c.disk_mb, 32);
  if (app.count("--disk-repeats") == 0) c.disk_repeats = 1;
  unless_given("--mesh-count", c.mesh_count, 40);
  unless_given("--frame-count", c.frame_count, 5000);
  unless_given("--replay-count", c.replay_count, 200);
}

/// The endpoints of both sides: a private domain and partition, the loopback configs.
void set_endpoints(bench::RecorderBenchConfig& c, const std::string& vendor, const std::string& recorder_vendor,
                   int domain, const std::string& deploy_dir) {
  const auto d = static_cast<uint32_t>(domain >= 0 ? domain : 200 + static_cast<int>(getpid() % 30));
  const std::string partition = "msk-bench-recorder-" + std::to_string(getpid());
  c.writer = {bus::parse_vendor(vendor), d, partition, deploy_dir};
  c.recorder = {bus::parse_vendor(recorder_vendor.empty() ? vendor : recorder_vendor), d, partition, deploy_dir};
}

/// Runs the replay timing in a child process, as `msk-bag play` runs apart from the recorder:
/// the recording side of this process then allocates from one malloc arena as `msk-bag
/// record` does, which the player's timing must not share. Returns whether it succeeded.
bool run_replay_in_child(const bench::RecorderBenchConfig& c) {
  std::fflush(stdout);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    bool ok = true;
    try {
      bench::Rig rig(c);
      guarded("replay", ok, [&] { bench::run_replay_bench(c, rig); });
    } catch (const std::exception& e) {
      bench::log("replay failed: %s", e.what());
      ok = false;
    }
    std::fflush(stdout);
    ::_exit(ok ? 0 : 1);  // the scratch directory is the parent's to remove
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"msk-bench-recorder: disk bandwidth, recording throughput (BagWriter and bus) and replay timing"};
  bench::RecorderBenchConfig c;
  bool quick = false, no_disk = false, no_record = false, no_replay = false;
  std::string dir = "/tmp", vendor = "cyclone", recorder_vendor, deploy_dir = MSK_BENCH_DEPLOY_DIR;
  int domain = -1;
  app.add_flag("--quick", quick, "one 32 MiB disk probe, 40 meshes, 5000 frames, 200 replayed frames");
  app.add_option("--dir", dir, "where the recordings go (a scratch directory is made in it)")->capture_default_str();
  app.add_option("--disk-mb", c.disk_mb, "MiB written by the disk probe")->capture_default_str();
  app.add_option("--disk-repeats", c.disk_repeats, "disk probes; the fastest is the peer")->capture_default_str();
  app.add_option("--mesh-count", c.mesh_count, "mesh samples per throughput case")->capture_default_str();
  app.add_option("--frame-count", c.frame_count, "marker frames per throughput case")->capture_default_str();
  app.add_option("--replay-count", c.replay_count, "frames in the replayed recording")->capture_default_str();
  app.add_option("--mesh-vertices", c.mesh_vertices, "vertices per mesh (3 floats each)")->capture_default_str();
  app.add_option("--frame-markers", c.frame_markers, "markers per frame")->capture_default_str();
  app.add_option("--vendor", vendor, "DDS vendor of both sides: cyclone or fastdds")->capture_default_str();
  app.add_option("--recorder-vendor", recorder_vendor, "vendor of the recording side (default: --vendor)");
  app.add_option("--domain", domain, "DDS domain (default: 200 + pid % 30)")->check(CLI::Range(0, 232));
  app.add_option("--deploy-dir", deploy_dir, "directory with the loopback configs")->capture_default_str();
  app.add_option("--only", c.only, "recording cases to run (bag|bus _ mesh|frame _ none|zstd, e.g. bus_frame_zstd)");
  app.add_flag("--no-disk", no_disk, "skip the disk probe (the ratios are then null)");
  app.add_flag("--no-record", no_record, "skip the recording throughputs");
  app.add_flag("--no-replay", no_replay, "skip the replay timing");
  CLI11_PARSE(app, argc, argv);
  if (quick) make_quick(c, app);
  try {
    set_endpoints(c, vendor, recorder_vendor, domain, deploy_dir);
    const bench::ScratchDir scratch(dir);
    c.dir = scratch.path();
    bool ok = true;
    // First, while this process has no thread: forking later would copy the DDS threads' locks.
    if (!no_replay) ok = run_replay_in_child(c);
    // As msk-bag record does: the figures are the recorder process's (recorder_node.hpp says why).
    msk::recorder::share_one_malloc_arena();
    double disk = 0;
    if (!no_disk) guarded("disk probe", ok, [&] { disk = run_disk_bench(c); });
    if (!no_record) {
      bench::Rig rig(c);
      bench::run_record_bench(c, rig, disk, ok);
    }
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-bench-recorder: %s\n", e.what());
    return 1;
  }
}
