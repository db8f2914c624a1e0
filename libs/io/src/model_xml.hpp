#pragma once
// XML helpers shared by the model-format readers (.osim, .nms): byte → UTF-8 text, tinyxml2
// document loading and element accessors that throw ParseError naming the file and the line.
#include <io/error.hpp>

#include <Eigen/Core>
#include <tinyxml2.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io::model_xml {

using tinyxml2::XMLElement;

/// The whole file as bytes. Throws IoError naming the file when it cannot be read.
std::vector<std::byte> read_file(const std::filesystem::path& path);

/// `bytes` as valid UTF-8: bytes that are not part of a valid UTF-8 sequence are taken as
/// Latin-1 characters (all non-ASCII bytes when the XML declaration names ISO-8859-1, Latin-1
/// or windows-1252). Throws ParseError (line) on a NUL byte.
std::string to_utf8_text(std::span<const std::byte> bytes, const std::string& file);

/// The `\\` of a Windows path replaced by '/'.
std::string normalise_separators(std::string path);

/// Element accessors bound to one input file, for errors that name it.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const noexcept { return file_; }

  /// Parses `text` into `doc`. Throws ParseError with the line tinyxml2 reports.
  void parse(tinyxml2::XMLDocument& doc, const std::string& text) const;

  /// Throws ParseError at the line of `at`, the reason prefixed by a description of `at`.
  [[noreturn]] void fail(const XMLElement& at, const std::string& reason) const;

  /// "<Tag name=\"...\">" for error messages.
  static std::string describe(const XMLElement& e);

  /// The first child element named `name`, or nullptr.
  static const XMLElement* child(const XMLElement& e, const char* name);
  /// The first child element named `name`; throws ParseError when absent.
  const XMLElement& require(const XMLElement& e, const char* name) const;
  /// The attribute; throws ParseError when absent.
  std::string attribute(const XMLElement& e, const char* name) const;

  /// The element's text with surrounding white space removed ("" when empty).
  static std::string text(const XMLElement& e);
  /// All white-space separated numbers of the element's text; each must be finite.
  std::vector<double> numbers(const XMLElement& e) const;
  /// Exactly `count` numbers.
  std::vector<double> numbers(const XMLElement& e, std::size_t count) const;
  /// Exactly one finite number.
  double number(const XMLElement& e) const;
  /// Exactly three finite numbers.
  Eigen::Vector3d vec3(const XMLElement& e) const;
  /// One integer.
  int64_t integer(const XMLElement& e) const;
  /// "true"/"false" (any case) or "1"/"0".
  bool boolean(const XMLElement& e) const;
  /// Parses one number token; `at` locates errors.
  double parse_number(std::string_view token, const XMLElement& at) const;

  /// Child `name`'s number, or `fallback` when the child is absent.
  double number_or(const XMLElement& e, const char* name, double fallback) const;
  /// Child `name`'s three numbers, or `fallback` when absent.
  Eigen::Vector3d vec3_or(const XMLElement& e, const char* name, const Eigen::Vector3d& fallback) const;
  /// Child `name`'s boolean, or `fallback` when absent.
  bool boolean_or(const XMLElement& e, const char* name, bool fallback) const;
  /// Child `name`'s text, or `fallback` when absent.
  static std::string text_or(const XMLElement& e, const char* name, const std::string& fallback);

 private:
  std::string file_;
};

/// White-space separated tokens of `text`.
std::vector<std::string_view> split_words(std::string_view text);

}  // namespace msk::io::model_xml
