#pragma once
/// \file The disk side of the recorder bench: a scratch directory, the sequential write
/// bandwidth of its disk (the peer of every recording throughput) and flushing files to it.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace bench {

/// A fresh directory under `parent` (mkdtemp), removed with its contents on destruction.
class ScratchDir {
 public:
  /// \throws std::system_error when it cannot be created.
  explicit ScratchDir(const std::filesystem::path& parent);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
};

/// A timed write of `bytes` to a file.
struct DiskFigures {
  uint64_t bytes = 0;
  double unsynced_seconds = 0;  ///< until the last write(2) returned
  double seconds = 0;           ///< until fdatasync returned
  /// Bandwidth in MB/s (10^6 bytes) over `s` seconds.
  double mb_per_s(double s) const { return s > 0 ? static_cast<double>(bytes) / 1e6 / s : 0.0; }
};

/// Writes `bytes` (rounded up to whole blocks) of incompressible data to a new file in `dir`
/// with write(2) in `block`-byte blocks, then fdatasync; removes the file.
/// \throws std::system_error on an I/O error.
DiskFigures measure_sequential_write(const std::filesystem::path& dir, uint64_t bytes, size_t block = 4u << 20);

/// fdatasync on every file of `files`. \throws std::system_error.
void sync_files(const std::vector<std::filesystem::path>& files);

/// The total size of `files` in bytes.
uint64_t total_size(const std::vector<std::filesystem::path>& files);

/// Removes `files` (errors ignored): each case deletes its recording once measured.
void remove_files(const std::vector<std::filesystem::path>& files) noexcept;

}  // namespace bench
