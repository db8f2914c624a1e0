#pragma once
// A whole file read into a string, and a string written as a whole file, for tests.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace msk::test_data {

/// The bytes of `file` ("" when it cannot be read).
inline std::string read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Replaces `file` with `text`.
inline void write_text_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
}

}  // namespace msk::test_data
