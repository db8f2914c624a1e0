#include "mesh_text.hpp"

#include <charconv>
#include <cmath>

namespace msk::io::meshio {

namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string quoted(std::string_view tok) {
  constexpr std::size_t max_shown = 40;
  std::string s(tok.substr(0, max_shown));
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
  return "'" + s + (tok.size() > max_shown ? "...'" : "'");
}

}  // namespace

void TextCursor::skip_blank_on_line() {
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (is_blank(c)) {
      ++pos_;
    } else if (comment_ != 0 && c == comment_) {
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    } else {
      break;
    }
  }
}

std::string_view TextCursor::take_token() {
  const std::size_t start = pos_;
  while (pos_ < text_.size()) {
    const char c = text_[pos_];
    if (is_blank(c) || c == '\n' || (comment_ != 0 && c == comment_)) break;
    ++pos_;
  }
  token_line_ = line_;
  return text_.substr(start, pos_ - start);
}

std::string_view TextCursor::token() {
  for (;;) {
    skip_blank_on_line();
    if (pos_ >= text_.size()) {
      token_line_ = line_;
      return {};
    }
    if (text_[pos_] != '\n') return take_token();
    ++pos_;
    ++line_;
  }
}

std::string_view TextCursor::token_on_line() {
  skip_blank_on_line();
  if (pos_ >= text_.size() || text_[pos_] == '\n') {
    token_line_ = line_;
    return {};
  }
  return take_token();
}

void TextCursor::end_line() {
  while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
  if (pos_ < text_.size()) {
    ++pos_;
    ++line_;
  }
}

bool TextCursor::at_end() {
  for (;;) {
    skip_blank_on_line();
    if (pos_ >= text_.size()) return true;
    if (text_[pos_] != '\n') return false;
    ++pos_;
    ++line_;
  }
}

void TextCursor::fail(const std::string& reason) const { throw ParseError(file_, Position::line, token_line_, reason); }

std::string_view TextCursor::expect(std::string_view what) {
  const std::string_view tok = token();
  if (tok.empty()) fail("unexpected end of file, expected " + std::string(what));
  return tok;
}

double TextCursor::to_real(std::string_view tok, std::string_view what) const {
  std::string_view t = tok;
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range) fail(std::string(what) + " " + quoted(tok) + " is out of range");
  if (ec != std::errc() || end != t.data() + t.size() || t.empty())
    fail("expected a number for " + std::string(what) + ", got " + quoted(tok));
  return v;
}

double TextCursor::to_finite(std::string_view tok, std::string_view what) const {
  const double v = to_real(tok, what);
  if (!std::isfinite(v)) fail(std::string(what) + " is not finite (" + quoted(tok) + ")");
  return v;
}

int64_t TextCursor::to_integer(std::string_view tok, std::string_view what) const {
  std::string_view t = tok;
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range) fail(std::string(what) + " " + quoted(tok) + " is out of range");
  if (ec != std::errc() || end != t.data() + t.size() || t.empty())
    fail("expected an integer for " + std::string(what) + ", got " + quoted(tok));
  return v;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

std::string escape_xml(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace msk::io::meshio
