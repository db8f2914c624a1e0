#include "mesh_bytes.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace msk::io::meshio {

namespace {

std::string system_reason() { return std::generic_category().message(errno); }

}  // namespace

std::vector<std::byte> read_file_bytes(const std::filesystem::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) throw IoError("cannot open " + path.string() + " for reading: " + system_reason());
  std::vector<std::byte> out;
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec) out.reserve(static_cast<std::size_t>(size));
  std::byte buf[1 << 16];
  for (;;) {
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    out.insert(out.end(), buf, buf + n);
    if (n < sizeof buf) break;
  }
  const bool failed = std::ferror(f) != 0;
  const std::string reason = failed ? system_reason() : "";
  std::fclose(f);
  if (failed) throw IoError("cannot read " + path.string() + ": " + reason);
  return out;
}

FileBytes::FileBytes(const std::filesystem::path& path) {
  constexpr off_t map_from = off_t{1} << 20;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw IoError("cannot open " + path.string() + " for reading: " + system_reason());
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size >= map_from) {
    void* m = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (m != MAP_FAILED) {
      map_ = m;
      map_size_ = static_cast<std::size_t>(st.st_size);
      view_ = std::span(static_cast<const std::byte*>(m), map_size_);
    }
  }
  ::close(fd);
  if (map_ == nullptr) {
    buffer_ = read_file_bytes(path);
    view_ = buffer_;
  }
}

FileBytes::~FileBytes() {
  if (map_ != nullptr) ::munmap(map_, map_size_);
}

void check_length_unit(double unit, const char* where) {
  if (!std::isfinite(unit) || unit <= 0.0)
    throw std::invalid_argument(std::string(where) + ": length_unit_m must be finite and > 0, got " +
                                std::to_string(unit));
}

void VectorSink::write(const void* data, std::size_t n) {
  const auto* p = static_cast<const std::byte*>(data);
  out_.insert(out_.end(), p, p + n);
}

FileSink::FileSink(const std::filesystem::path& path) : path_(path), file_(std::fopen(path.c_str(), "wb")) {
  if (file_ == nullptr) throw IoError("cannot open " + path.string() + " for writing: " + system_reason());
  // A large buffer: writers hand over arrays of megabytes or a few bytes of XML.
  std::setvbuf(file_, nullptr, _IOFBF, std::size_t{1} << 20);
}

FileSink::~FileSink() {
  if (file_ != nullptr) std::fclose(file_);
}

void FileSink::write(const void* data, std::size_t n) {
  if (file_ == nullptr) throw IoError("write to closed file " + path_.string());
  if (n != 0 && std::fwrite(data, 1, n, file_) != n)
    throw IoError("cannot write " + path_.string() + ": " + system_reason());
}

void FileSink::close() {
  if (file_ == nullptr) return;
  const bool failed = std::fflush(file_) != 0 || std::ferror(file_) != 0;
  const std::string reason = failed ? system_reason() : "";
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) throw IoError("cannot write " + path_.string() + ": " + reason);
}

void write_file_bytes(const std::filesystem::path& path, Bytes bytes) {
  FileSink sink(path);
  sink.write(bytes.data(), bytes.size());
  sink.close();
}

void ByteCursor::need(std::size_t n, std::string_view what) const {
  if (n > remaining())
    fail("truncated: " + std::string(what) + " needs " + std::to_string(n) + " bytes, " + std::to_string(remaining()) +
         " remain");
}

}  // namespace msk::io::meshio
