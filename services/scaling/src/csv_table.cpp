// The CSV table reader behind read_landmarks_csv and read_marker_mapping (see csv_table.hpp).
#include "csv_table.hpp"

#include <io/error.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>

namespace msk::scaling::csv {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// A cell quoted in a message: cut, so that a hostile megabyte-long cell does not become a
// megabyte-long error message.
std::string quote_cell(std::string_view s) {
  constexpr size_t kMax = 40;
  return "'" + std::string(s.substr(0, kMax)) + (s.size() > kMax ? "...'" : "'");
}

// Splits one line into trimmed cells. A cell starting with a double quote runs to the closing
// quote ("" inside is one quote), so names may contain commas. Quoted cells never span lines:
// landmark names do not need it and it keeps every error on one line.
std::vector<std::string> split_cells(std::string_view line, const Table& table, uint64_t line_number) {
  std::vector<std::string> cells;
  size_t i = 0;
  while (true) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::string cell;
    if (i < line.size() && line[i] == '"') {
      ++i;
      while (true) {
        if (i >= line.size()) table.fail(line_number, "unterminated quoted cell");
        if (line[i] == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          cell += '"';
          i += 2;
        } else if (line[i] == '"') {
          ++i;
          break;
        } else {
          cell += line[i++];
        }
      }
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != ',') table.fail(line_number, "text after a closing quote");
    } else {
      const size_t end = std::min(line.find(',', i), line.size());
      cell = std::string(trim(line.substr(i, end - i)));
      i = end;
    }
    cells.push_back(std::move(cell));
    if (i >= line.size()) return cells;
    ++i;  // the comma
  }
}

// Checks the header against the columns the caller knows.
void check_header(const Table& table, const std::vector<std::string>& header, uint64_t line,
                  const std::vector<std::string>& accepted, const std::vector<std::string>& required) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i].empty()) table.fail(line, "empty column name in the header (column " + std::to_string(i + 1) + ")");
    if (std::find(accepted.begin(), accepted.end(), header[i]) == accepted.end()) {
      std::string list;
      for (const auto& a : accepted) list += (list.empty() ? "" : ",") + a;
      table.fail(line, "unknown column " + quote_cell(header[i]) + " (accepted: " + list + ")");
    }
    if (std::find(header.begin(), header.begin() + static_cast<std::ptrdiff_t>(i), header[i]) !=
        header.begin() + static_cast<std::ptrdiff_t>(i))
      table.fail(line, "column " + quote_cell(header[i]) + " appears twice");
  }
  for (const auto& r : required) {
    if (std::find(header.begin(), header.end(), r) == header.end())
      table.fail(line, "missing column " + quote_cell(r) + " in the header");
  }
}

}  // namespace

std::string read_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw io::IoError(path.string() + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::IoError(path.string() + ": cannot open: " + std::strerror(errno));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw io::IoError(path.string() + ": read error");
  return text;
}

Table::Table(const std::filesystem::path& path, const std::vector<std::string>& accepted,
             const std::vector<std::string>& required)
    : file_(path.string()) {
  const std::string text = read_file(path);
  std::string_view rest(text);
  if (rest.substr(0, 3) == "\xEF\xBB\xBF") rest.remove_prefix(3);  // UTF-8 byte order mark
  uint64_t line_number = 0;
  bool have_header = false;
  while (!rest.empty()) {
    const size_t nl = rest.find('\n');
    std::string_view line = rest.substr(0, nl);
    rest.remove_prefix(nl == std::string_view::npos ? rest.size() : nl + 1);
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view content = trim(line);
    if (content.empty() || content.front() == '#') continue;
    auto cells = split_cells(line, *this, line_number);
    if (!have_header) {
      for (auto& c : cells) c = lower(c);
      check_header(*this, cells, line_number, accepted, required);
      header_ = std::move(cells);
      have_header = true;
      continue;
    }
    if (cells.size() != header_.size())
      fail(line_number, "expected " + std::to_string(header_.size()) + " cells as in the header, found " +
                            std::to_string(cells.size()));
    rows_.push_back({line_number, std::move(cells)});
  }
  if (!have_header) fail(std::max<uint64_t>(line_number, 1), "no header line (expected the column names)");
}

void Table::fail(uint64_t line, const std::string& reason) const {
  throw io::ParseError(file_, io::Position::line, line, reason);
}

std::optional<size_t> Table::column(std::string_view name) const {
  const auto it = std::find(header_.begin(), header_.end(), name);
  if (it == header_.end()) return std::nullopt;
  return static_cast<size_t>(it - header_.begin());
}

std::string_view Table::cell(const Row& row, std::string_view name) const {
  const auto c = column(name);
  return c ? std::string_view(row.cells[*c]) : std::string_view();
}

double Table::number(const Row& row, std::string_view name, std::optional<double> fallback) const {
  std::string_view s = cell(row, name);
  if (s.empty()) {
    if (fallback) return *fallback;
    fail(row.line, "empty " + std::string(name));
  }
  const std::string_view original = s;
  if (s.front() == '+') s.remove_prefix(1);  // from_chars rejects an explicit plus sign
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size())
    fail(row.line, std::string(name) + " is not a number: " + quote_cell(original));
  if (!std::isfinite(v)) fail(row.line, std::string(name) + " is not finite: " + quote_cell(original));
  return v;
}

LandmarkKind Table::kind(const Row& row, std::string_view name, LandmarkKind fallback) const {
  const std::string k = lower(cell(row, name));
  if (k.empty()) return fallback;
  if (k == "bony") return LandmarkKind::bony;
  if (k == "derived") return LandmarkKind::derived;
  if (k == "skin") return LandmarkKind::skin;
  fail(row.line,
       "unknown " + std::string(name) + " " + quote_cell(cell(row, name)) + " (expected bony, derived or skin)");
}

}  // namespace msk::scaling::csv
