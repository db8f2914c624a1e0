#pragma once
/// \file Child processes owned by the caller (benchmark roles, ddsperf, test peers) that are
/// always killed and reaped: on destruction, on an exception unwinding past them, and —
/// through PR_SET_PDEATHSIG — when the owner itself dies. Linux only (pidfd, close_range).
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace msk::process {

/// Where a child's standard output goes. Its stdin is always ours, and so is its stderr
/// except with ChildStdout::log_file.
enum class ChildStdout {
  to_stderr,  ///< merged into our stderr (diagnostics), so our own stdout stays clean
  capture,    ///< a pipe the owner reads with read_all(), read_line() or wait_for_line()
  discard,    ///< /dev/null
  log_file,   ///< stdout and stderr both appended to ChildSpec::log_file (created 0644)
};

/// How to start a child.
struct ChildSpec {
  std::string program;            ///< path (anything with a '/'), or a name looked up in PATH
  std::vector<std::string> args;  ///< arguments after the program name (argv[0] is `program`)
  std::vector<std::string> env;   ///< extra "NAME=value" entries, replacing ours of the same name
  ChildStdout out = ChildStdout::to_stderr;
  std::string log_file;  ///< with ChildStdout::log_file: the file both streams are appended to
  /// Start the child in a process group of its own, so that a terminal's Ctrl-C reaches only
  /// us and we decide when and in which order children stop (a supervisor).
  bool own_process_group = false;
};

/// One running child process. Move-only; the destructor terminates and reaps it.
/// Not thread-safe: one thread at a time may use an object.
class ChildProcess {
 public:
  /// Starts `spec.program` (see find_program()) with `spec.args`, our environment plus
  /// `spec.env`, and stdout as `spec.out`. The child has a clean signal mask, no inherited
  /// descriptors besides 0-2, and gets SIGKILL when the thread that constructed this object
  /// exits (the kernel's PR_SET_PDEATHSIG rule; construct it on a long-lived thread).
  /// Returns once the child has called exec.
  /// \throws std::runtime_error when the program is not found or not executable, or when
  ///   a pipe, fork or exec fails, or the log file cannot be opened (the message names the
  ///   program or file and the error).
  explicit ChildProcess(const ChildSpec& spec);

  /// Terminates the child like terminate() with its default grace unless it has already
  /// been reaped, and closes our descriptors. Never throws.
  ~ChildProcess();

  /// Takes over `other`'s child, captured output and buffered text; `other` is left owning
  /// nothing (its destructor does nothing, wait() returns nullopt, the readers throw).
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// The child's process id (-1 after a move). It stays valid for kill() only until the
  /// child has been reaped by wait() or terminate().
  pid_t pid() const noexcept { return pid_; }

  /// Waits up to `timeout` (0: just checks) for the child to exit, and reaps it. Returns
  /// its exit code (128 + signal number when a signal ended it), the same code again on
  /// later calls, or nullopt while it is still running (and on a moved-from object).
  /// Without pidfd support in the kernel the wait is a non-blocking check. Never throws.
  std::optional<int> wait(std::chrono::milliseconds timeout) noexcept;

  /// Sends SIGTERM, waits up to `grace` for the child to exit, then sends SIGKILL; always
  /// reaps. Returns the exit code as wait() does (the earlier one if already reaped, 255 on
  /// a moved-from object). Never throws.
  int terminate(std::chrono::milliseconds grace = std::chrono::seconds(3)) noexcept;

  /// Appends the child's remaining stdout to `out` — text buffered by read_line() first —
  /// until end of output or `timeout`. Returns true at end of output, false on timeout
  /// (text read so far is in `out`, and the next call continues from there).
  /// Precondition: started with ChildStdout::capture, else std::logic_error.
  /// \throws std::runtime_error when poll or read on the pipe fails.
  bool read_all(std::string& out, std::chrono::milliseconds timeout);

  /// Returns the next line of the child's stdout without its '\n', waiting up to `timeout`
  /// (0: only what is already there). At end of output, a last line without '\n' is still
  /// returned; after that, and on timeout, nullopt (a partial line stays buffered for the
  /// next call). Precondition: started with ChildStdout::capture, else std::logic_error.
  /// \throws std::runtime_error when poll or read on the pipe fails.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);

  /// Reads lines (consuming them) until one contains `needle`: that line when it is seen
  /// within `timeout`, nothing on timeout or end of output. Lines after the match stay unread.
  /// Precondition: started with ChildStdout::capture, else std::logic_error.
  /// \throws std::runtime_error when poll or read on the pipe fails.
  std::optional<std::string> wait_for_line(const std::string& needle, std::chrono::milliseconds timeout);

 private:
  enum class Read { data, eof, timeout };
  /// Appends one chunk of the captured stdout to `into`, waiting until `deadline`.
  Read read_some(std::string& into, std::chrono::steady_clock::time_point deadline);
  /// Throws std::logic_error naming `caller` unless stdout is captured.
  void require_capture(const char* caller) const;

  pid_t pid_ = -1;
  int pidfd_ = -1;
  int stdout_fd_ = -1;
  bool eof_ = false;
  std::string buffer_;  ///< captured stdout read by read_line() but not yet returned
  std::optional<int> status_;
};

/// The full path of program `name` if it names an executable regular file: `name` itself
/// when it contains a '/', else the first match in the directories of $PATH (an empty
/// entry is the current directory; no $PATH: /usr/local/bin:/usr/bin:/bin). Never throws
/// except std::bad_alloc.
std::optional<std::string> find_program(const std::string& name);

/// The absolute path of the running executable, from /proc/self/exe (to start ourselves
/// again in another role). \throws std::runtime_error when it cannot be read.
std::string self_executable();

}  // namespace msk::process
