#pragma once
/// \file A child process owned by a test: started with posix_spawn, killed and reaped
/// on destruction, its stdout readable line by line.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include <sys/types.h>

namespace msk::testing {

class ChildProcess {
 public:
  /// Starts `argv[0]` with the given arguments and extra "NAME=value" environment
  /// entries. \throws std::runtime_error when the process cannot be started.
  ChildProcess(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Waits for the next line of the child's stdout; nullopt on timeout or end of output.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  /// Waits for a line containing `needle`; true when seen before the timeout.
  bool wait_for_line(const std::string& needle, std::chrono::milliseconds timeout);
  /// Sends SIGTERM, waits up to `grace`, then SIGKILL; returns the exit status.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string buffer_;
};

/// Path of the running executable.
std::string self_executable();

}  // namespace msk::testing
