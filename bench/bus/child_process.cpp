#include "child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/syscall.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace bench {
namespace {

/// Throws a runtime_error naming `what` and errno.
[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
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
  for (auto& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

/// Milliseconds left until `deadline`, clamped to [0, INT_MAX] for poll().
int ms_until(std::chrono::steady_clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  return left.count() <= 0 ? 0 : static_cast<int>(std::min<long long>(left.count(), INT_MAX));
}

/// Decodes a waitpid status into an exit code (128 + signal for a signalled child).
int exit_code(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 255;
}

}  // namespace

std::optional<std::string> find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? std::optional(name) : std::nullopt;
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    const std::string candidate = dir + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return std::nullopt;
}

std::string self_executable() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) fail("readlink /proc/self/exe");
  return std::string(buf, static_cast<size_t>(n));
}

ChildProcess::ChildProcess(const ChildSpec& spec) {
  // Everything the child needs is prepared before fork: after it, only async-signal-safe calls.
  const auto program = find_program(spec.program);
  if (!program) throw std::runtime_error("program '" + spec.program + "' not found");
  std::vector<std::string> argv_s{spec.program};
  argv_s.insert(argv_s.end(), spec.args.begin(), spec.args.end());
  std::vector<std::string> env_s = merged_environment(spec.env);
  std::vector<char*> argv = c_array(argv_s);
  std::vector<char*> envp = c_array(env_s);
  int pipe_fds[2] = {-1, -1};
  if (spec.out == ChildStdout::capture && pipe2(pipe_fds, O_CLOEXEC) != 0) fail("pipe2");
  const int devnull = spec.out == ChildStdout::discard ? open("/dev/null", O_WRONLY | O_CLOEXEC) : -1;
  const pid_t parent = getpid();

  pid_ = fork();
  if (pid_ < 0) {
    const int err = errno;
    for (int fd : {pipe_fds[0], pipe_fds[1], devnull})
      if (fd >= 0) close(fd);
    errno = err;
    fail("fork");
  }
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int out_fd = spec.out == ChildStdout::capture ? pipe_fds[1] : spec.out == ChildStdout::discard ? devnull : 2;
    if (dup2(out_fd, 1) < 0) _exit(127);
    close_range(3, ~0U, 0);  // DDS sockets of the parent, the pipe's other end, ...
    execve(program->c_str(), argv.data(), envp.data());
    _exit(127);
  }
  if (devnull >= 0) close(devnull);
  if (spec.out == ChildStdout::capture) {
    close(pipe_fds[1]);
    stdout_fd_ = pipe_fds[0];
  }
  // -1 on kernels without pidfd: wait() then degrades, see there. (glibc 2.36's
  // <sys/pidfd.h> lacks C linkage for C++, hence the raw system call.)
  pidfd_ = static_cast<int>(syscall(SYS_pidfd_open, pid_, 0));
}

ChildProcess::ChildProcess(ChildProcess&& other) noexcept
    : pid_(other.pid_), pidfd_(other.pidfd_), stdout_fd_(other.stdout_fd_), status_(other.status_) {
  other.pid_ = -1;
  other.pidfd_ = -1;
  other.stdout_fd_ = -1;
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !status_) terminate();
  if (pidfd_ >= 0) close(pidfd_);
  if (stdout_fd_ >= 0) close(stdout_fd_);
}

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) {
  if (status_ || pid_ <= 0) return status_;
  if (pidfd_ >= 0) {
    pollfd p{pidfd_, POLLIN, 0};
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    int rc;
    do rc = poll(&p, 1, ms_until(deadline));
    while (rc < 0 && errno == EINTR);
    if (rc == 0) return std::nullopt;
  }
  // Without a pidfd (old kernels) a timed wait is not possible without polling: the wait
  // becomes a non-blocking check, and terminate() escalates to SIGKILL, which always ends it.
  int status = 0;
  pid_t r;
  do r = waitpid(pid_, &status, pidfd_ >= 0 ? 0 : WNOHANG);
  while (r < 0 && errno == EINTR);
  if (r == 0) return std::nullopt;
  status_ = r == pid_ ? exit_code(status) : 255;
  return status_;
}

int ChildProcess::terminate(std::chrono::milliseconds grace) {
  if (pid_ <= 0) return 255;
  if (status_) return *status_;
  kill(pid_, SIGTERM);
  if (auto code = wait(grace)) return *code;
  kill(pid_, SIGKILL);
  int status = 0;
  while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
  status_ = exit_code(status);
  return *status_;
}

bool ChildProcess::read_all(std::string& out, std::chrono::milliseconds timeout) {
  if (stdout_fd_ < 0) return true;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  char buf[4096];
  for (;;) {
    pollfd p{stdout_fd_, POLLIN, 0};
    const int rc = poll(&p, 1, ms_until(deadline));
    if (rc < 0 && errno == EINTR) continue;
    if (rc <= 0) return false;
    const ssize_t n = read(stdout_fd_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;  // EOF (or a read error: nothing more will come)
    out.append(buf, static_cast<size_t>(n));
  }
}

}  // namespace bench
