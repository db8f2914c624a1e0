#include <runtime/frame_gaps.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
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
constexpr size_t kDigits = 20;       // every uint64_t, so each store overwrites the whole text
constexpr size_t kReaderDigits = 6;  // after a space
constexpr size_t kText = kDigits + 1 + kReaderDigits;

std::optional<uint64_t> number(const char* begin, const char* end) {
  uint64_t v = 0;
  const auto [stop, ec] = std::from_chars(begin, end, v);
  if (ec != std::errc() || stop != end) return std::nullopt;
  return v;
}

void put_digits(char* out, size_t n, uint64_t v) {
  std::memset(out, '0', n);
  for (size_t i = n; i-- > 0 && v > 0; v /= 10) out[i] = static_cast<char>('0' + v % 10);
}
}  // namespace

LastFrameFile::LastFrameFile(const std::filesystem::path& path)
    : fd_(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
  if (fd_ < 0) throw std::runtime_error("cannot open the frame file '" + path.string() + "': " + std::strerror(errno));
  char text[kText] = {};
  const ssize_t n = ::pread(fd_, text, kText, 0);
  if (n >= static_cast<ssize_t>(kDigits)) previous_ = number(text, text + kDigits);
  if (previous_ && n == static_cast<ssize_t>(kText) && text[kDigits] == ' ')
    if (const auto r = number(text + kDigits + 1, text + kText)) previous_readers_ = static_cast<size_t>(*r);
}

LastFrameFile::~LastFrameFile() {
  if (fd_ >= 0) ::close(fd_);
}

LastFrameFile::LastFrameFile(LastFrameFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), previous_(other.previous_), previous_readers_(other.previous_readers_) {}

LastFrameFile& LastFrameFile::operator=(LastFrameFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    previous_ = other.previous_;
    previous_readers_ = other.previous_readers_;
  }
  return *this;
}

// NOLINTNEXTLINE(readability-make-member-function-const): it changes no member but rewrites the file it owns.
void LastFrameFile::store(uint64_t frame, size_t readers) noexcept {
  if (fd_ < 0) return;
  char text[kText];
  put_digits(text, kDigits, frame);
  text[kDigits] = ' ';
  put_digits(text + kDigits + 1, kReaderDigits, std::min<uint64_t>(readers, 999999));
  [[maybe_unused]] const ssize_t n = ::pwrite(fd_, text, kText, 0);
}

ResumeGate::ResumeGate(std::optional<size_t> readers, std::chrono::milliseconds limit, Clock clock)
    : readers_(readers.value_or(0)),
      clock_(timing::or_steady(std::move(clock))),
      deadline_(clock_() + limit),
      open_(readers_ == 0) {}

bool ResumeGate::open(size_t matched) {
  if (!open_ && (matched >= readers_ || clock_() >= deadline_)) open_ = true;
  return open_;
}

}  // namespace msk::runtime
