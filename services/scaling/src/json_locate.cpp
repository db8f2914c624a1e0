// Locating a value of a well-formed JSON text by its path (see json_locate.hpp). The scanner
// trusts that the text parsed, but still never reads past its end, so a text that did not parse
// only yields a poor offset, never undefined behaviour.
#include "json_locate.hpp"

namespace msk::scaling::json_locate {

namespace {

class Scanner {
 public:
  explicit Scanner(std::string_view text) : t_(text) {}

  size_t at() const { return i_; }
  bool done() const { return i_ >= t_.size(); }
  char peek() const { return done() ? '\0' : t_[i_]; }
  void advance() {
    if (!done()) ++i_;
  }

  void skip_space() {
    while (!done() && (t_[i_] == ' ' || t_[i_] == '\t' || t_[i_] == '\n' || t_[i_] == '\r')) ++i_;
  }

  // At an opening quote: returns the raw contents and moves past the closing quote.
  std::string_view string() {
    advance();
    const size_t start = i_;
    while (!done() && t_[i_] != '"') i_ += t_[i_] == '\\' ? 2 : 1;
    if (i_ > t_.size()) i_ = t_.size();
    const std::string_view s = t_.substr(start, i_ - start);
    advance();
    return s;
  }

  // Skips one value. Containers are skipped by counting brackets rather than by recursion, so
  // a deeply nested document cannot exhaust the stack.
  void skip_value() {
    skip_space();
    if (peek() == '"') {
      string();
      return;
    }
    if (peek() != '{' && peek() != '[') {
      while (!done() && std::string_view(",]} \t\r\n").find(t_[i_]) == std::string_view::npos) ++i_;
      return;
    }
    size_t depth = 0;
    do {
      const char c = peek();
      if (c == '"') {
        string();
        continue;
      }
      if (c == '{' || c == '[') ++depth;
      if (c == '}' || c == ']') --depth;
      advance();
    } while (depth > 0 && !done());
  }

  // In a container, after a value: moves past the separating comma, if any.
  void skip_comma() {
    skip_space();
    if (peek() == ',') advance();
    skip_space();
  }

  // At '{': moves to the value of member `name`; false (position unspecified) when absent.
  bool enter_member(std::string_view name) {
    advance();
    skip_space();
    while (peek() == '"') {
      const std::string_view key = string();
      skip_space();
      advance();  // the colon
      skip_space();
      if (key == name) return true;
      skip_value();
      skip_comma();
    }
    return false;
  }

  // At '[': moves to element `index`; false when the array is shorter.
  bool enter_element(size_t index) {
    advance();
    skip_space();
    for (size_t k = 0; !done() && peek() != ']'; ++k) {
      if (k == index) return true;
      skip_value();
      skip_comma();
    }
    return false;
  }

 private:
  std::string_view t_;
  size_t i_ = 0;
};

}  // namespace

uint64_t offset_of(std::string_view text, const Path& path) {
  Scanner s(text);
  s.skip_space();
  uint64_t found = s.at();
  for (const auto& step : path) {
    bool entered = false;
    if (const auto* name = std::get_if<std::string>(&step); name != nullptr && s.peek() == '{') {
      entered = s.enter_member(*name);
    } else if (const auto* index = std::get_if<size_t>(&step); index != nullptr && s.peek() == '[') {
      entered = s.enter_element(*index);
    }
    if (!entered) break;
    found = s.at();
  }
  return found;
}

std::string pointer(const Path& path) {
  std::string out;
  for (const auto& step : path) {
    out += '/';
    if (const auto* name = std::get_if<std::string>(&step)) {
      out += *name;
    } else {
      out += std::to_string(std::get<size_t>(step));
    }
  }
  return out.empty() ? "/" : out;
}

}  // namespace msk::scaling::json_locate
