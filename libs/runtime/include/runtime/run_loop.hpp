#pragma once
/// \file The run loop behind every service's main: stop on SIGINT/SIGTERM, after --seconds
/// or --frames, a progress line once a second, errors to stderr once each, and the status
/// set to stopping on the way out.
#include <runtime/status.hpp>

#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>

namespace msk::runtime {

/// The run options every service takes.
struct RunFlags {
  double seconds = 0;   ///< stop after this long (0: until a stop signal)
  uint64_t frames = 0;  ///< stop after this many frames (0: no limit)
  bool quiet = false;   ///< no progress line

  /// Adds --seconds, --frames (described by `frames_help`) and --quiet to `app`, bound to
  /// this object, which must outlive the parsing.
  void add_to(CLI::App& app, const std::string& frames_help = "stop after this many frames");
};

/// Makes SIGINT and SIGTERM request a stop (stop_requested()) instead of ending the process.
void install_stop_signals();
/// Whether a stop was requested by a signal or request_stop().
bool stop_requested() noexcept;
/// Requests a stop, as a signal does (async-signal-safe).
void request_stop() noexcept;
/// The flag behind stop_requested(), for code that takes a stop flag.
const std::atomic<bool>& stop_flag() noexcept;

/// Why run_loop() returned.
enum class StopReason { signal, seconds, frames, finished };

/// What the loop drives.
struct LoopHooks {
  /// Handles what arrives within the timeout; returns the frames completed meanwhile.
  std::function<uint64_t(std::chrono::milliseconds)> spin;
  /// The progress line printed once a second (empty function: none).
  std::function<std::string()> progress;
  /// The node's last error, printed to stderr whenever it changes (empty function: none).
  std::function<std::string()> last_error;
  /// Whether the node has finished its job by itself (a trial source at its end).
  std::function<bool()> finished;
  /// Set to stopping when the loop ends (null: none).
  StatusPublisher* status = nullptr;
};

/// Runs `hooks.spin` until a stop is requested, `flags.seconds` have passed, `flags.frames`
/// frames are done or `hooks.finished` says so. `program` prefixes every line printed
/// ("msk-fusion"). Exceptions from the hooks propagate (the status is set to stopping first).
StopReason run_loop(const std::string& program, const RunFlags& flags, const LoopHooks& hooks);

}  // namespace msk::runtime
