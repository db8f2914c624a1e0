#include "motion_text.hpp"

#include <io/error.hpp>

#include <array>
#include <cctype>
#include <charconv>
#include <fstream>
#include <iterator>
#include <system_error>

namespace msk::io::motion_detail {

std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(path.string() + ": read failed");
  return text;
}

bool LineCursor::next(std::string_view& line) {
  if (pos_ >= text_.size()) return false;
  size_t end = pos_;
  while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
  line = text_.substr(pos_, end - pos_);
  if (end < text_.size()) {
    const bool cr = text_[end] == '\r';
    ++end;
    if (cr && end < text_.size() && text_[end] == '\n') ++end;  // CRLF
  }
  pos_ = end;
  ++line_number_;
  return true;
}

namespace {
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }
}  // namespace

std::string_view trim(std::string_view s) {
  size_t b = 0;
  size_t e = s.size();
  while (b < e && is_space(s[b])) ++b;
  while (e > b && is_space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

bool is_blank(std::string_view s) { return trim(s).empty(); }

std::vector<std::string_view> split_tabs(std::string_view s) {
  std::vector<std::string_view> cells;
  size_t start = 0;
  for (;;) {
    const size_t tab = s.find('\t', start);
    if (tab == std::string_view::npos) {
      cells.push_back(s.substr(start));
      return cells;
    }
    cells.push_back(s.substr(start, tab - start));
    start = tab + 1;
  }
}

std::vector<std::string_view> split_whitespace(std::string_view s) {
  std::vector<std::string_view> cells;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    const size_t b = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    if (i > b) cells.push_back(s.substr(b, i - b));
  }
  return cells;
}

std::vector<std::string_view> split_cells(std::string_view s) {
  std::vector<std::string_view> cells;
  if (s.find('\t') == std::string_view::npos) return split_whitespace(s);
  cells = split_tabs(s);
  for (auto& c : cells) c = trim(c);
  while (!cells.empty() && cells.back().empty()) cells.pop_back();
  return cells;
}

std::optional<double> parse_double(std::string_view cell) {
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  if (cell.empty() || cell.front() == '+' || cell.front() == ' ') return std::nullopt;
  double v = 0.0;
  const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  // Out-of-range values (1e999) are rejected as not being numbers we can represent.
  if (ec != std::errc() || ptr != cell.data() + cell.size()) return std::nullopt;
  return v;
}

std::optional<int64_t> parse_int(std::string_view cell) {
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  if (cell.empty() || cell.front() == '+') return std::nullopt;
  int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  if (ec != std::errc() || ptr != cell.data() + cell.size()) return std::nullopt;
  return v;
}

std::string to_lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string format_shortest(double v) {
  std::array<char, 64> buf{};
  const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  if (ec != std::errc()) return "nan";  // cannot happen: 64 characters hold any double
  return std::string(buf.data(), ptr);
}

std::optional<double> units_per_metre(std::string_view units) {
  const std::string u = to_lower(trim(units));
  if (u == "mm") return 1000.0;
  if (u == "cm") return 100.0;
  if (u == "dm") return 10.0;
  if (u == "m") return 1.0;
  return std::nullopt;
}

std::string quote_cell(std::string_view cell) {
  std::string out = "'";
  for (char c : cell.substr(0, 40)) out += (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) ? '?' : c;
  if (cell.size() > 40) out += "...";
  return out + "'";
}

}  // namespace msk::io::motion_detail
