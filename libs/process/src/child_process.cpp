#include <process/child_process.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <utility>

extern char** environ;

namespace msk::process {
namespace {

using Clock = std::chrono::steady_clock;

/// Throws a runtime_error naming `what` and the error `err`.
[[noreturn]] void fail(const std::string& what, int err = errno) {
  throw std::runtime_error(what + ": " + std::strerror(err));
}

/// Closes every descriptor in `fds` that is open (>= 0), keeping errno.
void close_all(std::initializer_list<int> fds) {
  const int err = errno;
  for (int fd : fds)
    if (fd >= 0) close(fd);
  errno = err;
}

/// Our environment with `extra` ("NAME=value") replacing or adding entries.
std::vector<std::string> merged_environment(const std::vector<std::string>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    bool overridden = false;
    for (const auto& x : extra) overridden = overridden || x.substr(0, x.find('=')) == name;
    if (!overridden) env.push_back(entry);
  }
  env.insert(env.end(), extra.begin(), extra.end());
  return env;
}

/// A NULL-terminated char* array over `strings` (which must outlive it).
std::vector<char*> c_array(std::vector<std::string>& strings) {
  std::vector<char*> out;
  out.reserve(strings.size() + 1);
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

/// Milliseconds left until `deadline`, clamped to [0, INT_MAX] for poll().
int ms_until(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return left.count() <= 0 ? 0 : static_cast<int>(std::min<long long>(left.count(), INT_MAX));
}

/// Decodes a waitpid status into an exit code (128 + signal for a signalled child).
int exit_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 255;
}

/// Blocks until `pid` has exited and reaps it; its exit code (255 if it cannot be waited for).
int reap(pid_t pid) {
  int status = 0;
  pid_t r = 0;
  do r = waitpid(pid, &status, 0);
  while (r < 0 && errno == EINTR);
  return r == pid ? exit_code(status) : 255;
}

/// True when `path` is a regular file we may execute.
bool is_executable_file(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(path.c_str(), X_OK) == 0;
}

}  // namespace

std::optional<std::string> find_program(const std::string& name) {
  if (name.empty()) return std::nullopt;
  if (name.find('/') != std::string::npos) return is_executable_file(name) ? std::optional(name) : std::nullopt;
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    std::string candidate = dir + "/" + name;
    if (is_executable_file(candidate)) return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

std::string self_executable() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf);
  if (n < 0) fail("readlink /proc/self/exe");
  if (n == 0 || static_cast<size_t>(n) >= sizeof buf) throw std::runtime_error("readlink /proc/self/exe: bad length");
  return {buf, static_cast<size_t>(n)};
}

ChildProcess::ChildProcess(const ChildSpec& spec) {
  // Everything the child needs is prepared before fork: after it, only async-signal-safe
  // calls (other threads of ours may hold locks the child would inherit locked).
  const auto program = find_program(spec.program);
  if (!program) throw std::runtime_error("program '" + spec.program + "' not found or not executable");
  std::vector<std::string> argv_s{spec.program};
  argv_s.insert(argv_s.end(), spec.args.begin(), spec.args.end());
  std::vector<std::string> env_s = merged_environment(spec.env);
  const std::vector<char*> argv = c_array(argv_s);
  const std::vector<char*> envp = c_array(env_s);

  // The child reports a failure before or in exec as its errno on `status_pipe`; the pipe
  // is close-on-exec, so end of file there means the exec succeeded.
  int status_pipe[2] = {-1, -1};
  int out_pipe[2] = {-1, -1};
  if (pipe2(status_pipe, O_CLOEXEC) != 0) fail("pipe2");
  if (spec.out == ChildStdout::capture && pipe2(out_pipe, O_CLOEXEC) != 0) {
    close_all({status_pipe[0], status_pipe[1]});
    fail("pipe2");
  }
  const bool to_file = spec.out == ChildStdout::discard || spec.out == ChildStdout::log_file;
  const int devnull = spec.out == ChildStdout::discard ? open("/dev/null", O_WRONLY | O_CLOEXEC)
                      : spec.out == ChildStdout::log_file
                          ? open(spec.log_file.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644)
                          : -1;
  if (to_file && devnull < 0) {
    const int err = errno;
    close_all({status_pipe[0], status_pipe[1]});
    fail(spec.out == ChildStdout::discard ? "open /dev/null" : "open log file '" + spec.log_file + "'", err);
  }
  const int child_out = spec.out == ChildStdout::capture ? out_pipe[1] : to_file ? devnull : STDERR_FILENO;
  const bool log_stderr = spec.out == ChildStdout::log_file;
  const bool own_group = spec.own_process_group;
  const pid_t parent = getpid();

  pid_ = fork();
  if (pid_ < 0) {
    close_all({status_pipe[0], status_pipe[1], out_pipe[0], out_pipe[1], devnull});
    fail("fork");
  }
  if (pid_ == 0) {
    // Assumes descriptors 0-2 are open in the parent, so the pipes are all above them.
    const auto report = [&](int err) {
      [[maybe_unused]] const ssize_t n = write(status_pipe[1], &err, sizeof err);
      _exit(127);
    };
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (own_group && setpgid(0, 0) != 0) report(errno);
    if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    if (dup2(child_out, STDOUT_FILENO) < 0) report(errno);
    if (log_stderr && dup2(child_out, STDERR_FILENO) < 0) report(errno);
    // Everything else goes (DDS sockets of the parent, the pipes' other ends, ...) except
    // the status pipe, which exec closes.
    const auto keep = static_cast<unsigned>(status_pipe[1]);
    if (keep > 3) close_range(3, keep - 1, 0);
    close_range(keep + 1, ~0U, 0);
    execve(program->c_str(), argv.data(), envp.data());
    report(errno);
  }

  close_all({status_pipe[1], out_pipe[1], devnull});
  int child_errno = 0;
  ssize_t n = 0;
  do n = read(status_pipe[0], &child_errno, sizeof child_errno);
  while (n < 0 && errno == EINTR);
  close(status_pipe[0]);
  if (n == static_cast<ssize_t>(sizeof child_errno)) {
    reap(pid_);
    close_all({out_pipe[0]});
    fail("cannot start '" + *program + "'", child_errno);
  }
  stdout_fd_ = out_pipe[0];
  // -1 on kernels without pidfd: wait() then degrades, see there. (glibc 2.36's
  // <sys/pidfd.h> lacks C linkage for C++, hence the raw system call.)
  pidfd_ = static_cast<int>(syscall(SYS_pidfd_open, pid_, 0));
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(std::exchange(other.pid_, -1)),
      pidfd_(std::exchange(other.pidfd_, -1)),
      stdout_fd_(std::exchange(other.stdout_fd_, -1)),
      eof_(std::exchange(other.eof_, true)),
      buffer_(std::move(other.buffer_)),
      status_(std::exchange(other.status_, std::nullopt)) {
  other.buffer_.clear();
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !status_) terminate();
  close_all({pidfd_, stdout_fd_});
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) noexcept {
  if (status_ || pid_ <= 0) return status_;
  bool exited = false;  // known to have exited, so a blocking waitpid returns at once
  if (pidfd_ >= 0) {
    pollfd p{pidfd_, POLLIN, 0};
    const auto deadline = Clock::now() + timeout;
    int rc = 0;
    do rc = poll(&p, 1, ms_until(deadline));
    while (rc < 0 && errno == EINTR);
    if (rc == 0) return std::nullopt;
    exited = rc > 0;
  }
  // Without a pidfd (old kernels) a timed wait is not possible without polling: the wait
  // becomes a non-blocking check, and terminate() escalates to SIGKILL, which always ends it.
  int status = 0;
  pid_t r = 0;
  do r = waitpid(pid_, &status, exited ? 0 : WNOHANG);
  while (r < 0 && errno == EINTR);
  if (r == 0) return std::nullopt;
  status_ = r == pid_ ? exit_code(status) : 255;
  return status_;
}

int ChildProcess::terminate(std::chrono::milliseconds grace) noexcept {
  if (pid_ <= 0) return 255;
  if (status_) return *status_;
  kill(pid_, SIGTERM);
  if (auto code = wait(grace)) return *code;
  kill(pid_, SIGKILL);
  status_ = reap(pid_);
  return *status_;
}

void ChildProcess::require_capture(const char* caller) const {
  if (stdout_fd_ < 0)
    throw std::logic_error(std::string("ChildProcess::") + caller + ": stdout was not captured (ChildStdout::capture)");
}

ChildProcess::Read ChildProcess::read_some(std::string& into, Clock::time_point deadline) {
  if (eof_) return Read::eof;
  char chunk[4096];
  for (;;) {
    pollfd p{stdout_fd_, POLLIN, 0};
    const int rc = poll(&p, 1, ms_until(deadline));
    if (rc < 0 && errno == EINTR) continue;
    if (rc < 0) fail("poll on the child's stdout");
    if (rc == 0) return Read::timeout;
    const ssize_t n = read(stdout_fd_, chunk, sizeof chunk);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n < 0) fail("read from the child's stdout");
    if (n == 0) {
      eof_ = true;
      return Read::eof;
    }
    into.append(chunk, static_cast<size_t>(n));
    return Read::data;
  }
}

bool ChildProcess::read_all(std::string& out, std::chrono::milliseconds timeout) {
  require_capture("read_all");
  const auto deadline = Clock::now() + timeout;
  out += buffer_;
  buffer_.clear();
  for (;;) {
    const Read r = read_some(out, deadline);
    if (r != Read::data) return r == Read::eof;
    // A child writing without pause would keep poll() ready past the deadline.
    if (Clock::now() >= deadline) return false;
  }
}

std::optional<std::string> ChildProcess::read_line(std::chrono::milliseconds timeout) {
  require_capture("read_line");
  const auto deadline = Clock::now() + timeout;
  size_t searched = 0;  // buffer_[0, searched) holds no '\n'
  for (bool first = true;; first = false) {
    if (const size_t nl = buffer_.find('\n', searched); nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    searched = buffer_.size();
    if (!first && Clock::now() >= deadline) return std::nullopt;
    switch (read_some(buffer_, deadline)) {
      case Read::data:
        break;
      case Read::timeout:
        return std::nullopt;
      case Read::eof:
        if (buffer_.empty()) return std::nullopt;
        return std::exchange(buffer_, std::string());
    }
  }
}

std::optional<std::string> ChildProcess::wait_for_line(const std::string& needle, std::chrono::milliseconds timeout) {
  require_capture("wait_for_line");
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    auto line = read_line(std::chrono::milliseconds(ms_until(deadline)));
    if (!line || line->find(needle) != std::string::npos) return line;
    // A child printing lines without pause would otherwise keep us here past the deadline.
    if (Clock::now() >= deadline) return std::nullopt;
  }
}

}  // namespace msk::process
