#pragma once
/// \file One benchmark result as a single-line JSON object (docs/benchmarks.md).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace bench {

/// Builds a flat JSON object, keys in insertion order. Non-finite numbers become null.
class JsonLine {
 public:
  JsonLine& add(std::string_view key, std::string_view value);
  JsonLine& add(std::string_view key, const char* value) { return add(key, std::string_view(value)); }
  JsonLine& add(std::string_view key, double value);
  JsonLine& add(std::string_view key, int64_t value);
  JsonLine& add(std::string_view key, uint64_t value) { return add(key, static_cast<int64_t>(value)); }
  JsonLine& add(std::string_view key, int value) { return add(key, static_cast<int64_t>(value)); }
  JsonLine& add(std::string_view key, bool value);
  /// Adds `value`, or null when absent.
  JsonLine& add(std::string_view key, const std::optional<double>& value);

  /// The object text, without a trailing newline.
  std::string str() const { return "{" + body_ + "}"; }

  /// Prints the object as one line on stdout and flushes (results only ever go there).
  void emit() const;

 private:
  JsonLine& raw(std::string_view key, std::string_view json);
  std::string body_;
};

/// `text` as a JSON string literal, with quotes.
std::string json_quote(std::string_view text);

}  // namespace bench
