#include "file_io.hpp"

#include <security/files.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace msk::security::detail {

namespace {

/// Closes a file descriptor on scope exit.
class Fd {
 public:
  explicit Fd(int fd) noexcept : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const noexcept { return fd_; }
  /// Closes now; returns false (errno set) when close(2) fails.
  bool close() noexcept {
    const int fd = fd_;
    fd_ = -1;
    return ::close(fd) == 0;
  }

 private:
  int fd_;
};

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what) {
  throw SecurityError(file, what + ": " + std::strerror(errno));
}

void write_all(int fd, std::string_view content, const std::filesystem::path& tmp) {
  while (!content.empty()) {
    const ssize_t n = ::write(fd, content.data(), content.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(tmp, "cannot write");
    content.remove_prefix(static_cast<std::size_t>(n));
  }
}

void write_new(const std::filesystem::path& tmp, std::string_view content, mode_t mode) {
  Fd fd(::open(tmp.c_str(), O_CREAT | O_WRONLY | O_TRUNC | O_CLOEXEC, mode));
  if (fd.get() < 0) fail(tmp, "cannot create");
  if (::fchmod(fd.get(), mode) != 0) fail(tmp, "cannot set the mode");
  write_all(fd.get(), content, tmp);
  if (::fsync(fd.get()) != 0) fail(tmp, "cannot flush");
  if (!fd.close()) fail(tmp, "cannot close");
}

}  // namespace

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot read");
  std::ostringstream out;
  out << in.rdbuf();
  if (in.bad()) fail(file, "cannot read");
  return std::move(out).str();
}

void write_file_atomically(const std::filesystem::path& file, std::string_view content, mode_t mode) {
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  try {
    write_new(tmp, content, mode);
    if (std::rename(tmp.c_str(), file.c_str()) != 0) fail(file, "cannot replace with " + tmp.string());
  } catch (const SecurityError&) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

}  // namespace msk::security::detail
