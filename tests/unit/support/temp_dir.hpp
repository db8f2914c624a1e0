#pragma once
// A fresh temporary directory for one test, removed with everything in it when it goes.
#include <filesystem>
#include <random>
#include <string>
#include <system_error>

namespace msk::test_data {

/// A uniquely named folder under the system temporary directory, created on construction and
/// removed (recursively, errors ignored) on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "msk-test-") {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / (prefix + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  /// The folder.
  const std::filesystem::path& path() const noexcept { return path_; }
  /// A path inside the folder.
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace msk::test_data
