#pragma once
// The supervisor driven for real: child processes, their status on the bus, the live table.
#include "node/status_monitor.hpp"

#include <launch/supervisor.hpp>

#include <deploy/deployment.hpp>
#include <process/child_process.hpp>

#include <bus/participant.hpp>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace msk::launch::cli {

/// How `msk-launch run` runs.
struct LaunchOptions {
  std::string host;     ///< run this host's services (empty: every host)
  std::string bin_dir;  ///< where the programs are
  std::string log_dir;  ///< service logs (empty: <deployment>-logs)
  double seconds = 0;   ///< stop after this long (0: until a stop signal)
  bool quiet = false;   ///< no live table
};

/// Runs one host's services (or those of every local host; network-namespace hosts through a
/// launcher of their own inside the namespace).
class Launcher {
 public:
  /// \throws std::invalid_argument for an unknown host; bus errors.
  Launcher(const deploy::Deployment& deployment, LaunchOptions options);
  /// Supervises until a stop signal, the time limit, or nothing is left to run; stops
  /// everything in reverse start order. Returns 0, or 1 after naming the failed services.
  int run();

 private:
  void start(size_t i);
  void reap();
  void observe();
  void act(const std::vector<Decision>& decisions);
  void report(bool force);
  void stop_everything();
  deploy::ServiceSpec namespace_launcher(const deploy::HostSpec& host) const;
  /// The services' frame files' folder ($MSK_STATE_DIR): LOGDIR/state.
  std::filesystem::path state_dir() const { return std::filesystem::path(options_.log_dir) / "state"; }

  const deploy::Deployment& deployment_;
  LaunchOptions options_;
  std::vector<deploy::ServiceSpec> launchers_;  ///< stand-ins for namespace hosts
  std::unique_ptr<bus::Participant> participant_;
  std::unique_ptr<StatusMonitor> monitor_;
  std::unique_ptr<LaunchStatusWriter> writer_;
  std::unique_ptr<Supervisor> supervisor_;
  std::vector<std::optional<process::ChildProcess>> children_;
  std::vector<std::string> last_lines_;                 ///< per service, the last line printed (not a terminal)
  std::chrono::steady_clock::time_point last_table_{};  ///< when the live table was drawn
};

}  // namespace msk::launch::cli
