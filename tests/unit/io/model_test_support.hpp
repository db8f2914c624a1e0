#pragma once
// Shared helpers of the model-format tests (.osim, .nms): dataset paths, text mutation for
// malformed-input corpora, and a check that parsing throws ParseError at an expected line.
#include <io/error.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace msk::io::model_test {

/// A file of the dataset root given by ctest (MSK_DATA_ROOT); empty when unset or absent.
inline std::filesystem::path data_file(const std::string& relative) {
  const char* root = std::getenv("MSK_DATA_ROOT");
  if (root == nullptr) return {};
  const auto p = std::filesystem::path(root) / relative;
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

/// Declares `var`, the dataset file `relative`; fails the test when it is absent.
// NOLINTNEXTLINE(cppcoreguidelines-macro-usage): GTEST_FAIL returns from the test body, which declares `var`.
#define MSK_REQUIRE_DATA(var, relative)                                         \
  const auto var = ::msk::io::model_test::data_file(relative);                  \
  if ((var).empty()) GTEST_FAIL() << "MSK_DATA_ROOT unset or " << (relative) << " missing"

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::span<const std::byte> bytes_of(const std::string& text) {
  return std::as_bytes(std::span<const char>(text.data(), text.size()));
}

/// Occurrences of `needle` in `text`.
inline std::size_t count(std::string_view text, std::string_view needle) {
  std::size_t n = 0;
  for (auto at = text.find(needle); at != std::string_view::npos; at = text.find(needle, at + needle.size())) ++n;
  return n;
}

/// 1-based line of byte `offset` of `text`.
inline uint64_t line_at(std::string_view text, std::size_t offset) {
  return 1 + static_cast<uint64_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

/// `text` with its first `from` (searched from `start`) replaced by `to`; the line of the
/// replacement goes to *line when given. Fails the test when `from` is absent.
inline std::string replace_first(const std::string& text, const std::string& from, const std::string& to,
                                 uint64_t* line = nullptr, std::size_t start = 0) {
  const auto at = text.find(from, start);
  EXPECT_NE(at, std::string::npos) << "corpus seed lacks '" << from << "'";
  if (at == std::string::npos) return text;
  if (line != nullptr) *line = line_at(text, at);
  return text.substr(0, at) + to + text.substr(at + from.size());
}

/// Runs `fn` expecting a ParseError naming `file` by line, at `line` when nonzero.
/// Returns the message (empty when the expectation failed).
inline std::string expect_parse_error(const std::function<void()>& fn, const std::string& file, uint64_t line = 0) {
  try {
    fn();
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.kind(), Position::line) << e.what();
    EXPECT_GE(e.where(), 1U) << e.what();
    if (line != 0) {
      EXPECT_EQ(e.where(), line) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ParseError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected ParseError for " << file << ", nothing was thrown";
  return {};
}

/// A malformed-input corpus of one reader: `parse` reads bytes as the file `name`.
class MalformedCorpus {
 public:
  using Parse = std::function<void(std::span<const std::byte>, const std::string&)>;
  MalformedCorpus(Parse parse, std::string name) : parse_(std::move(parse)), name_(std::move(name)) {}
  const std::string& name() const { return name_; }
  /// Expects `text` to be refused with a ParseError naming the file, at `line` when nonzero,
  /// with `contains` in its message when given.
  void expect_error_at(const std::string& text, uint64_t line = 0, const char* contains = nullptr) const {
    const std::string message = expect_parse_error([&] { parse_(bytes_of(text), name_); }, name_, line);
    if (contains != nullptr) {
      EXPECT_NE(message.find(contains), std::string::npos) << message;
    }
  }

 private:
  Parse parse_;
  std::string name_;
};

/// A fixture holding the text of one dataset file, read in SetUp; fails when it is absent.
class DatasetText : public ::testing::Test {
 protected:
  explicit DatasetText(std::string relative) : relative_(std::move(relative)) {}
  void SetUp() override {
    const auto path = data_file(relative_);
    if (path.empty()) GTEST_FAIL() << "MSK_DATA_ROOT unset or " << relative_ << " missing";
    text_ = slurp(path);
  }
  std::string text_;

 private:
  std::string relative_;
};

}  // namespace msk::io::model_test
