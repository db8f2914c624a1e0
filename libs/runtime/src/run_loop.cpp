#include <runtime/run_loop.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>

namespace msk::runtime {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_stop_signal(int) { g_stop.store(true); }

// Sets the status to stopping however the loop is left.
struct StoppingOnExit {
  StatusPublisher* status;
  ~StoppingOnExit() {
    if (!status) return;
    try {
      status->stop();
    } catch (...) {  // a destructor must not throw; the process is on its way out
    }
  }
};

}  // namespace

void RunFlags::add_to(CLI::App& app, const std::string& frames_help) {
  app.add_option("--seconds", seconds, "stop after this long (0: until SIGINT/SIGTERM)");
  app.add_option("--frames", frames, frames_help);
  app.add_flag("--quiet", quiet, "no per-second progress line");
}

void install_stop_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

bool stop_requested() noexcept { return g_stop.load(); }

void request_stop() noexcept { g_stop.store(true); }

const std::atomic<bool>& stop_flag() noexcept { return g_stop; }

StopReason run_loop(const std::string& program, const RunFlags& flags, const LoopHooks& hooks) {
  StoppingOnExit stopping{hooks.status};
  const auto start = std::chrono::steady_clock::now();
  auto last_print = start;
  uint64_t frames = 0;
  std::string last_error;
  while (!stop_requested()) {
    frames += hooks.spin(std::chrono::milliseconds(100));
    if (hooks.last_error)
      if (auto e = hooks.last_error(); !e.empty() && e != last_error) {
        last_error = std::move(e);
        std::fprintf(stderr, "%s: %s\n", program.c_str(), last_error.c_str());
      }
    const auto now = std::chrono::steady_clock::now();
    if (!flags.quiet && hooks.progress && now - last_print > std::chrono::seconds(1)) {
      last_print = now;
      std::printf("%s: %s\n", program.c_str(), hooks.progress().c_str());
      std::fflush(stdout);
    }
    if (flags.frames > 0 && frames >= flags.frames) return StopReason::frames;
    if (flags.seconds > 0 && now - start > std::chrono::duration<double>(flags.seconds)) return StopReason::seconds;
    if (hooks.finished && hooks.finished()) return StopReason::finished;
  }
  return StopReason::signal;
}

}  // namespace msk::runtime
