#include <runtime/frame_gaps.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace msk::runtime {

uint64_t FrameGaps::saw(const std::string& key, uint64_t frame) {
  std::lock_guard lock(mutex_);
  auto it = newest_.find(key);
  if (it == newest_.end()) {
    newest_.emplace(key, frame);
    const uint64_t skipped = resume_after_ && frame > *resume_after_ + 1 ? frame - *resume_after_ - 1 : 0;
    missed_ += skipped;
    return skipped;
  }
  if (frame <= it->second) return 0;
  const uint64_t skipped = frame - it->second - 1;
  it->second = frame;
  missed_ += skipped;
  return skipped;
}

uint64_t FrameGaps::missed() const {
  std::lock_guard lock(mutex_);
  return missed_;
}

namespace {
constexpr size_t kDigits = 20;  // every uint64_t, so each store overwrites the whole text
}

LastFrameFile::LastFrameFile(const std::filesystem::path& path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open the frame file '" + path.string() + "': " + std::strerror(errno));
  char text[kDigits + 1] = {};
  const ssize_t n = ::pread(fd_, text, kDigits, 0);
  uint64_t frame = 0;
  if (n > 0) {
    const auto [end, ec] = std::from_chars(text, text + n, frame);
    if (ec == std::errc() && end == text + n) previous_ = frame;
  }
}

LastFrameFile::~LastFrameFile() {
  if (fd_ >= 0) ::close(fd_);
}

LastFrameFile::LastFrameFile(LastFrameFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), previous_(other.previous_) {}

LastFrameFile& LastFrameFile::operator=(LastFrameFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    previous_ = other.previous_;
  }
  return *this;
}

void LastFrameFile::store(uint64_t frame) noexcept {
  if (fd_ < 0) return;
  char text[kDigits];
  std::memset(text, '0', kDigits);
  for (size_t i = kDigits; i-- > 0 && frame > 0; frame /= 10) text[i] = static_cast<char>('0' + frame % 10);
  [[maybe_unused]] const ssize_t n = ::pwrite(fd_, text, kDigits, 0);
}

}  // namespace msk::runtime
