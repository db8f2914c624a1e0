#include "model_xml.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>

namespace msk::io::model_xml {

namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// True when the XML declaration at the start of `bytes` names a single-byte Western encoding.
bool declares_latin1(std::span<const std::byte> bytes) {
  const std::size_t n = std::min<std::size_t>(bytes.size(), 256);
  std::string head(reinterpret_cast<const char*>(bytes.data()), n);
  const auto end = head.find("?>");
  if (head.rfind("<?xml", 0) != 0 || end == std::string::npos) return false;
  head.resize(end);
  const auto at = head.find("encoding");
  if (at == std::string::npos) return false;
  const auto quote = head.find_first_of("\"'", at);
  if (quote == std::string::npos) return false;
  const auto close = head.find(head[quote], quote + 1);
  if (close == std::string::npos) return false;
  const std::string enc = lower(std::string_view(head).substr(quote + 1, close - quote - 1));
  return enc == "iso-8859-1" || enc == "iso8859-1" || enc == "latin1" || enc == "latin-1" ||
         enc == "windows-1252" || enc == "cp1252";
}

// Length of the valid UTF-8 sequence starting at bytes[i], or 0 when it is not valid.
std::size_t utf8_sequence_length(std::span<const std::byte> bytes, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned>(bytes[k]); };
  const unsigned c = b(i);
  std::size_t len = 0;
  unsigned lo = 0x80;
  unsigned hi = 0xBF;
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) {
    len = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    len = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    len = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + len > bytes.size()) return 0;
  if (b(i + 1) < lo || b(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < len; ++k) {
    if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
  }
  return len;
}

}  // namespace

std::vector<std::byte> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::vector<char> chars((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(path.string() + ": read failed");
  std::vector<std::byte> bytes(chars.size());
  std::transform(chars.begin(), chars.end(), bytes.begin(), [](char c) { return static_cast<std::byte>(c); });
  return bytes;
}

std::string to_utf8_text(std::span<const std::byte> bytes, const std::string& file) {
  const bool latin1 = declares_latin1(bytes);
  std::string out;
  out.reserve(bytes.size() + bytes.size() / 64);
  uint64_t line = 1;
  for (std::size_t i = 0; i < bytes.size();) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c == 0) throw ParseError(file, Position::line, line, "NUL byte in XML text");
    if (c == '\n') ++line;
    const std::size_t len = (latin1 && c >= 0x80) ? 0 : utf8_sequence_length(bytes, i);
    if (len == 0) {  // a Latin-1 character: U+0080..U+00FF as two UTF-8 bytes
      out.push_back(static_cast<char>(0xC0 | (c >> 6)));
      out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
      ++i;
      continue;
    }
    out.append(reinterpret_cast<const char*>(bytes.data() + i), len);
    i += len;
  }
  return out;
}

std::string normalise_separators(std::string path) {
  std::replace(path.begin(), path.end(), '\\', '/');
  return path;
}

std::vector<std::string_view> split_words(std::string_view text) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && is_space(text[i])) ++i;
    const std::size_t start = i;
    while (i < text.size() && !is_space(text[i])) ++i;
    if (i > start) words.push_back(text.substr(start, i - start));
  }
  return words;
}

void Reader::parse(tinyxml2::XMLDocument& doc, const std::string& text) const {
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    const int line = std::max(1, doc.ErrorLineNum());
    throw ParseError(file_, Position::line, static_cast<uint64_t>(line),
                     std::string("malformed XML (") + doc.ErrorName() + ")");
  }
  if (doc.RootElement() == nullptr) throw ParseError(file_, Position::line, 1, "no root element");
}

void Reader::fail(const XMLElement& at, const std::string& reason) const {
  throw ParseError(file_, Position::line, static_cast<uint64_t>(std::max(1, at.GetLineNum())),
                   describe(at) + ": " + reason);
}

std::string Reader::describe(const XMLElement& e) {
  std::string d = std::string("<") + e.Name();
  if (const char* name = e.Attribute("name")) d += std::string(" name=\"") + name + "\"";
  else if (const char* upper = e.Attribute("Name")) d += std::string(" Name=\"") + upper + "\"";
  return d + ">";
}

const XMLElement* Reader::child(const XMLElement& e, const char* name) { return e.FirstChildElement(name); }

const XMLElement& Reader::require(const XMLElement& e, const char* name) const {
  const XMLElement* c = e.FirstChildElement(name);
  if (c == nullptr) fail(e, std::string("missing <") + name + ">");
  return *c;
}

std::string Reader::attribute(const XMLElement& e, const char* name) const {
  const char* v = e.Attribute(name);
  if (v == nullptr) fail(e, std::string("missing attribute ") + name);
  return v;
}

std::string Reader::text(const XMLElement& e) {
  const char* t = e.GetText();
  if (t == nullptr) return {};
  std::string_view s(t);
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return std::string(s);
}

double Reader::parse_number(std::string_view token, const XMLElement& at) const {
  std::string_view digits = token;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
  if (ec == std::errc::result_out_of_range) fail(at, "number out of range: '" + std::string(token) + "'");
  if (ec != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
    fail(at, "not a number: '" + std::string(token.substr(0, 40)) + "'");
  }
  if (!std::isfinite(v)) fail(at, "non-finite number: '" + std::string(token) + "'");
  return v;
}

std::vector<double> Reader::numbers(const XMLElement& e) const {
  const char* t = e.GetText();
  std::vector<double> out;
  if (t == nullptr) return out;
  for (const auto word : split_words(t)) out.push_back(parse_number(word, e));
  return out;
}

std::vector<double> Reader::numbers(const XMLElement& e, std::size_t count) const {
  std::vector<double> out = numbers(e);
  if (out.size() != count) {
    fail(e, "expected " + std::to_string(count) + " numbers, found " + std::to_string(out.size()));
  }
  return out;
}

double Reader::number(const XMLElement& e) const { return numbers(e, 1)[0]; }

Eigen::Vector3d Reader::vec3(const XMLElement& e) const {
  const auto v = numbers(e, 3);
  return {v[0], v[1], v[2]};
}

int64_t Reader::integer(const XMLElement& e) const {
  const std::string t = text(e);
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size() || t.empty()) fail(e, "not an integer: '" + t.substr(0, 40) + "'");
  return v;
}

bool Reader::boolean(const XMLElement& e) const {
  const std::string t = lower(text(e));
  if (t == "true" || t == "1") return true;
  if (t == "false" || t == "0") return false;
  fail(e, "not a boolean: '" + t.substr(0, 40) + "'");
}

double Reader::number_or(const XMLElement& e, const char* name, double fallback) const {
  const XMLElement* c = child(e, name);
  return c != nullptr ? number(*c) : fallback;
}

Eigen::Vector3d Reader::vec3_or(const XMLElement& e, const char* name, const Eigen::Vector3d& fallback) const {
  const XMLElement* c = child(e, name);
  return c != nullptr ? vec3(*c) : fallback;
}

bool Reader::boolean_or(const XMLElement& e, const char* name, bool fallback) const {
  const XMLElement* c = child(e, name);
  return c != nullptr ? boolean(*c) : fallback;
}

std::string Reader::text_or(const XMLElement& e, const char* name, const std::string& fallback) {
  const XMLElement* c = child(e, name);
  return c != nullptr ? text(*c) : fallback;
}

}  // namespace msk::io::model_xml
