#include "json_line.hpp"

#include <cmath>
#include <cstdio>

namespace bench {

std::string json_quote(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

JsonLine& JsonLine::raw(std::string_view key, std::string_view json) {
  if (!body_.empty()) body_ += ',';
  body_ += json_quote(key);
  body_ += ':';
  body_ += json;
  return *this;
}

JsonLine& JsonLine::add(std::string_view key, std::string_view value) { return raw(key, json_quote(value)); }

JsonLine& JsonLine::add(std::string_view key, double value) {
  if (!std::isfinite(value)) return raw(key, "null");
  // Three decimals are finer than any figure here resolves; trailing zeros are dropped.
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", value);
  std::string s(buf);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return raw(key, s);
}

JsonLine& JsonLine::add(std::string_view key, int64_t value) { return raw(key, std::to_string(value)); }

JsonLine& JsonLine::add(std::string_view key, bool value) { return raw(key, value ? "true" : "false"); }

JsonLine& JsonLine::add(std::string_view key, const std::optional<double>& value) {
  return value ? add(key, *value) : raw(key, "null");
}

void JsonLine::emit() const {
  const std::string line = str() + "\n";
  std::fwrite(line.data(), 1, line.size(), stdout);
  std::fflush(stdout);
}

}  // namespace bench
