#include "file.hpp"

#include <mcap/errors.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/uio.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <limits>

namespace mcap::detail {

Fd& Fd::operator=(Fd&& o) noexcept {
  if (this != &o) {
    reset();
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}

int Fd::close() noexcept {
  if (fd_ < 0) return 0;
  const int r = ::close(fd_);
  fd_ = -1;
  return r == 0 ? 0 : errno;
}

void Fd::reset() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::string errno_text(const std::filesystem::path& file, const std::string& what, int err) {
  return file.string() + ": " + what + ": " + std::strerror(err);
}

Fd open_read(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError(errno_text(file, "cannot open for reading", errno));
  return Fd(fd);
}

Fd open_write(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(errno_text(file, "cannot create", errno));
  return Fd(fd);
}

uint64_t file_size(const Fd& fd, const std::filesystem::path& file) {
  struct stat st {};
  if (::fstat(fd.get(), &st) != 0) throw IoError(errno_text(file, "cannot stat", errno));
  return static_cast<uint64_t>(st.st_size);
}

bool read_at(const Fd& fd, const std::filesystem::path& file, uint64_t offset, std::byte* out, uint64_t size) {
  while (size > 0) {
    if (offset > static_cast<uint64_t>(std::numeric_limits<off_t>::max())) return false;
    const size_t want = static_cast<size_t>(std::min<uint64_t>(size, 1u << 30));
    const ssize_t n = ::pread(fd.get(), out, want, static_cast<off_t>(offset));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(errno_text(file, "read error at byte " + std::to_string(offset), errno));
    }
    if (n == 0) return false;
    out += n;
    offset += static_cast<uint64_t>(n);
    size -= static_cast<uint64_t>(n);
  }
  return true;
}

Buffer read_buffer(const Fd& fd, const std::filesystem::path& file, uint64_t offset, uint64_t size) {
  if (size > kMaxRecordBytes) {
    throw Malformed("record of " + std::to_string(size) + " bytes is over the 1 GiB limit of this reader");
  }
  Buffer out = Buffer::uninitialised(size);
  if (!read_at(fd, file, offset, out.data.get(), size)) throw Malformed("the file ends inside the record");
  return out;
}

int write_all(const Fd& fd, ByteSpan data) noexcept {
  const std::byte* p = data.data();
  size_t left = data.size();
  while (left > 0) {
    const ssize_t n = ::write(fd.get(), p, std::min<size_t>(left, 1u << 30));
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return ENOSPC;  // no progress without an error: treat as full
    p += n;
    left -= static_cast<size_t>(n);
  }
  return 0;
}

int write_all(const Fd& fd, std::span<const ByteSpan> pieces) noexcept {
  std::array<iovec, 64> iov{};  // a chunk of gathered payloads is a few dozen pieces
  size_t first = 0, skip = 0;   // the first piece not yet written whole, and its bytes written
  while (first < pieces.size()) {
    size_t n = 0;
    for (size_t i = first; i < pieces.size() && n < iov.size(); ++i) {
      const ByteSpan p = pieces[i].subspan(i == first ? skip : 0);
      if (p.empty()) continue;
      iov[n++] = {const_cast<std::byte*>(p.data()), p.size()};  // NOLINT(cppcoreguidelines-pro-type-const-cast)
    }
    if (n == 0) return 0;
    const ssize_t w = ::writev(fd.get(), iov.data(), static_cast<int>(n));
    if (w < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (w == 0) return ENOSPC;  // as write_all
    auto left = static_cast<size_t>(w);
    while (first < pieces.size() && left >= pieces[first].size() - skip) {
      left -= pieces[first].size() - skip;
      ++first;
      skip = 0;
    }
    skip += left;
  }
  return 0;
}

int truncate_to(const Fd& fd, uint64_t size) noexcept {
  int err = 0;
  while (::ftruncate(fd.get(), static_cast<off_t>(size)) != 0) {
    if (errno != EINTR) {
      err = errno;
      break;
    }
  }
  if (::lseek(fd.get(), static_cast<off_t>(size), SEEK_SET) < 0 && err == 0) err = errno;
  return err;
}

}  // namespace mcap::detail
