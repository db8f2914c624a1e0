#include "disk.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <random>
#include <string>
#include <system_error>

namespace bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

/// Seconds since `start`.
double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// `size` bytes of pseudo-random data: nothing for a compressing or deduplicating disk to shrink.
std::vector<std::byte> random_block(size_t size) {
  std::vector<std::byte> block(size);
  std::mt19937_64 rng(12345);
  for (size_t i = 0; i + 8 <= size; i += 8) {
    const uint64_t v = rng();
    std::memcpy(block.data() + i, &v, sizeof v);
  }
  return block;
}

/// Writes all of `data` to `fd`, looping over partial writes.
void write_block(int fd, const std::vector<std::byte>& data, const fs::path& file) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw_errno("write " + file.string());
    done += static_cast<size_t>(n);
  }
}

}  // namespace

ScratchDir::ScratchDir(const fs::path& parent) {
  fs::create_directories(parent);
  std::string templ = (parent / "msk-bench-recorder-XXXXXX").string();
  if (::mkdtemp(templ.data()) == nullptr) throw_errno("mkdtemp " + templ);
  path_ = templ;
}

ScratchDir::~ScratchDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

DiskFigures measure_sequential_write(const fs::path& dir, uint64_t bytes, size_t block) {
  const fs::path file = dir / "sequential_write.bin";
  const std::vector<std::byte> data = random_block(block);
  const uint64_t blocks = (bytes + block - 1) / block;
  const auto start = Clock::now();
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw_errno("open " + file.string());
  DiskFigures f{.bytes = blocks * block};
  try {
    for (uint64_t b = 0; b < blocks; ++b) write_block(fd, data, file);
    f.unsynced_seconds = since(start);
    if (::fdatasync(fd) != 0) throw_errno("fdatasync " + file.string());
    f.seconds = since(start);
  } catch (...) {
    ::close(fd);
    remove_files({file});
    throw;
  }
  ::close(fd);
  remove_files({file});
  return f;
}

void sync_files(const std::vector<fs::path>& files) {
  for (const auto& file : files) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw_errno("open " + file.string());
    const int rc = ::fdatasync(fd);
    const int err = errno;
    ::close(fd);
    if (rc != 0) throw std::system_error(err, std::generic_category(), "fdatasync " + file.string());
  }
}

uint64_t total_size(const std::vector<fs::path>& files) {
  uint64_t n = 0;
  for (const auto& file : files) n += fs::file_size(file);
  return n;
}

void remove_files(const std::vector<fs::path>& files) noexcept {
  for (const auto& file : files) {
    std::error_code ec;
    fs::remove(file, ec);
  }
}

}  // namespace bench
