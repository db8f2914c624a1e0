#pragma once
// Shared helpers of the motion-format tests (TRC, C3D, MOT): dataset and corpus paths, and a
// check that a call throws ParseError naming the expected file and position.
#include <io/error.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include <unistd.h>

namespace msk::io::test {

/// ../shared/data as given by ctest (MSK_DATA_ROOT); empty when unset.
inline std::filesystem::path data_root() {
  const char* root = std::getenv("MSK_DATA_ROOT");
  return root == nullptr ? std::filesystem::path() : std::filesystem::path(root);
}

/// A dataset file, or an empty path when the data is absent (the test then fails).
inline std::filesystem::path data_file(const std::string& relative) {
  const auto root = data_root();
  if (root.empty()) return {};
  const auto p = root / relative;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

inline std::filesystem::path corpus_file(const std::string& relative) {
  return std::filesystem::path(MSK_TEST_CORPUS_DIR) / relative;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Runs `fn`, expecting a ParseError whose file() is `file`, whose position kind is `kind`
/// and (when `where` is nonzero) whose position is `where`; what() must name the file.
/// Returns the message (empty when the expectation failed).
inline std::string expect_parse_error(const std::function<void()>& fn, const std::string& file, Position kind,
                                      uint64_t where = 0) {
  try {
    fn();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.kind(), kind) << e.what();
    if (where != 0) {
      EXPECT_EQ(e.where(), where) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ParseError, got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected ParseError for " << file << ", nothing was thrown";
  return {};
}

/// A fresh empty directory under the system temp dir for files a test writes.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("msk_io_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace msk::io::test
