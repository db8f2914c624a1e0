#pragma once
/// \file Child processes the benchmark starts (its own pong/source roles, ddsperf) that are
/// always killed and reaped: on destruction, on an exception unwinding past them, and —
/// through PR_SET_PDEATHSIG — when the benchmark itself dies.
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace bench {

/// Where a child's standard output goes.
enum class ChildStdout {
  to_stderr,  ///< merged into our stderr (diagnostics), so our stdout stays JSON only
  capture,    ///< a pipe the parent reads with read_all()
  discard,    ///< /dev/null
};

/// How to start a child.
struct ChildSpec {
  std::string program;                 ///< path, or a name looked up in PATH
  std::vector<std::string> args;       ///< arguments after the program name
  std::vector<std::string> env;        ///< extra "NAME=value" entries, overriding ours
  ChildStdout out = ChildStdout::to_stderr;
};

/// One running child process. Move-only; the destructor terminates and reaps it.
class ChildProcess {
 public:
  /// Forks and execs `spec`. The child gets SIGKILL if this process dies, a clean signal
  /// mask and no inherited descriptors besides 0-2. \throws std::runtime_error.
  explicit ChildProcess(const ChildSpec& spec);
  ~ChildProcess();
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const noexcept { return pid_; }

  /// Waits up to `timeout` for the child to exit and reaps it. Returns its exit code
  /// (128 + signal when killed by one), or nullopt when it is still running.
  std::optional<int> wait(std::chrono::milliseconds timeout);

  /// Sends SIGTERM, waits up to `grace`, then SIGKILLs; always reaps. Returns the exit code.
  int terminate(std::chrono::milliseconds grace = std::chrono::seconds(3));

  /// Reads the captured stdout until EOF or `timeout`; false on timeout (text read so far
  /// is kept in `out`).
  bool read_all(std::string& out, std::chrono::milliseconds timeout);

 private:
  pid_t pid_ = -1;
  int pidfd_ = -1;
  int stdout_fd_ = -1;
  std::optional<int> status_;
};

/// The full path of program `name` (searched in PATH unless it contains a '/'), if executable.
std::optional<std::string> find_program(const std::string& name);

/// The path of the running executable (to re-execute ourselves in another role).
std::string self_executable();

}  // namespace bench
