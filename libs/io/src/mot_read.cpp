// OpenSim .mot/.sto reader (see io/mot.hpp).
#include <io/error.hpp>
#include <io/mot.hpp>

#include "motion_text.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

namespace msk::io {

using motion_detail::LineCursor;
using motion_detail::quote_cell;
using motion_detail::to_lower;
using motion_detail::trim;

std::optional<Eigen::Index> CoordinateTrial::column_index(std::string_view column) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == column) return static_cast<Eigen::Index>(i);
  return std::nullopt;
}

bool is_translational_coordinate_name(std::string_view column) {
  const std::string n = to_lower(trim(column));
  if (n == "tx" || n == "ty" || n == "tz") return true;
  if (n.size() >= 3) {
    const std::string_view tail = std::string_view(n).substr(n.size() - 3);
    if (tail == "_tx" || tail == "_ty" || tail == "_tz") return true;
  }
  return n.find("translation") != std::string::npos;
}

namespace {

struct HeaderInfo {
  std::optional<int64_t> n_rows;
  std::optional<int64_t> n_columns;
  uint64_t n_rows_line = 0;
  uint64_t n_columns_line = 0;
};

/// Cells of a names or data row: split on tabs and on runs of spaces; trailing tabs ignored;
/// an empty cell between two tabs is kept as "" so that the caller reports it.
std::vector<std::string_view> row_cells(std::string_view line) {
  auto tabbed = motion_detail::split_tabs(line);
  for (auto& c : tabbed) c = trim(c);
  while (!tabbed.empty() && tabbed.back().empty()) tabbed.pop_back();
  std::vector<std::string_view> cells;
  for (const auto& c : tabbed) {
    if (c.empty()) {
      cells.emplace_back();
      continue;
    }
    for (const auto& w : motion_detail::split_whitespace(c)) cells.push_back(w);
  }
  return cells;
}

HeaderInfo parse_header(LineCursor& cursor, const std::string& file, CoordinateTrial& out) {
  HeaderInfo info;
  std::string_view line;
  bool first = true;
  auto count = [&](std::string_view value, std::optional<int64_t>& slot, uint64_t& slot_line, const char* key) {
    slot = motion_detail::parse_int(trim(value));
    slot_line = cursor.line_number();
    if (!slot)
      out.warnings.push_back(file + ":line " + std::to_string(slot_line) + ": " + key + " " + quote_cell(trim(value)) +
                             " is not an integer; ignored");
  };
  while (cursor.next(line)) {
    const std::string_view t = trim(line);
    if (to_lower(t) == "endheader") return info;
    if (t.empty()) continue;
    const size_t eq = t.find('=');
    if (eq == std::string_view::npos) {
      const auto words = motion_detail::split_whitespace(t);
      const std::string key = to_lower(words[0]);
      if (words.size() == 2 && key == "datarows")
        count(words[1], info.n_rows, info.n_rows_line, "datarows");
      else if (words.size() == 2 && key == "datacolumns")
        count(words[1], info.n_columns, info.n_columns_line, "datacolumns");
      else if (first)
        out.name = std::string(t);
      first = false;
      continue;
    }
    first = false;
    const std::string key(trim(t.substr(0, eq)));
    const std::string_view value = trim(t.substr(eq + 1));
    out.header[key] = std::string(value);
    const std::string k = to_lower(key);
    if (k == "nrows")
      count(value, info.n_rows, info.n_rows_line, "nRows");
    else if (k == "ncolumns")
      count(value, info.n_columns, info.n_columns_line, "nColumns");
    else if (k == "indegrees") {
      const std::string v = to_lower(value);
      if (v == "yes" || v == "true")
        out.in_degrees_source = true;
      else if (v == "no" || v == "false")
        out.in_degrees_source = false;
      else
        throw ParseError(file, Position::line, cursor.line_number(),
                         "inDegrees must be yes or no, not " + quote_cell(value));
    }
  }
  throw ParseError(file, Position::line, cursor.line_number() + 1, "no endheader line before the end of the file");
}

}  // namespace

CoordinateTrial parse_mot(std::string_view text, const std::string& source_name, const MotReadOptions& options) {
  CoordinateTrial out;
  out.source = source_name;
  const std::string& file = source_name;
  auto warn = [&](uint64_t line, const std::string& what) {
    out.warnings.push_back(file + ":line " + std::to_string(line) + ": " + what);
  };
  LineCursor cursor(text);
  const HeaderInfo info = parse_header(cursor, file, out);
  if (std::none_of(out.header.begin(), out.header.end(),
                   [](const auto& kv) { return to_lower(kv.first) == "indegrees"; }))
    warn(cursor.line_number(), "no inDegrees in the header; values are taken as radians and metres");

  std::string_view line;
  std::vector<std::string_view> columns;
  while (cursor.next(line)) {
    if (motion_detail::is_blank(line)) continue;
    columns = row_cells(line);
    break;
  }
  const uint64_t names_line = cursor.line_number();
  if (columns.empty()) throw ParseError(file, Position::line, names_line + 1, "no column names after endheader");
  std::set<std::string> seen;
  for (const auto& c : columns) {
    if (c.empty()) throw ParseError(file, Position::line, names_line, "empty column name between two tabs");
    if (!seen.insert(std::string(c)).second) warn(names_line, "duplicate column name " + quote_cell(c));
  }
  if (to_lower(columns[0]) != "time") warn(names_line, "first column is " + quote_cell(columns[0]) + ", expected time");
  const size_t cols = columns.size();
  for (size_t i = 1; i < cols; ++i) out.names.emplace_back(columns[i]);

  std::vector<double> data;
  while (cursor.next(line)) {
    if (motion_detail::is_blank(line)) continue;
    const uint64_t ln = cursor.line_number();
    const auto cells = row_cells(line);
    if (cells.size() != cols)
      throw ParseError(file, Position::line, ln,
                       "row holds " + std::to_string(cells.size()) + " values, expected " + std::to_string(cols) +
                           " (one per column)");
    for (size_t i = 0; i < cols; ++i) {
      const auto v = motion_detail::parse_double(cells[i]);
      if (!v && cells[i].empty())
        throw ParseError(file, Position::line, ln, "empty value in column " + quote_cell(columns[i]));
      if (!v)
        throw ParseError(file, Position::line, ln,
                         "value " + quote_cell(cells[i]) + " in column " + quote_cell(columns[i]) + " is not a number");
      if (!std::isfinite(*v) && (i == 0 || !options.allow_non_finite_values))
        throw ParseError(file, Position::line, ln, "value in column " + quote_cell(columns[i]) + " is not finite");
      if (i == 0)
        out.times_s.push_back(*v);
      else
        data.push_back(*v);
    }
  }
  const auto rows = static_cast<Eigen::Index>(out.times_s.size());
  const auto ncoord = static_cast<Eigen::Index>(cols - 1);
  out.values = Eigen::Map<const CoordinateValues>(data.data(), rows, ncoord);

  if (info.n_rows && *info.n_rows != rows)
    warn(info.n_rows_line, "header claims " + std::to_string(*info.n_rows) + " rows but the file holds " +
                               std::to_string(rows) + "; the data is used");
  if (info.n_columns && *info.n_columns != static_cast<int64_t>(cols))
    warn(info.n_columns_line, "header claims " + std::to_string(*info.n_columns) + " columns but the names row holds " +
                                  std::to_string(cols) + "; the data is used");
  for (size_t i = 1; i < out.times_s.size(); ++i) {
    if (!(out.times_s[i] > out.times_s[i - 1])) {
      warn(names_line, "times do not increase (row " + std::to_string(i + 1) + ")");
      break;
    }
  }

  out.translational.resize(out.names.size());
  for (size_t c = 0; c < out.names.size(); ++c) {
    const bool listed = std::find(options.translational_columns.begin(), options.translational_columns.end(),
                                  out.names[c]) != options.translational_columns.end();
    out.translational[c] = (listed || is_translational_coordinate_name(out.names[c])) ? 1 : 0;
  }
  if (out.in_degrees_source && options.convert_to_radians) {
    constexpr double kRadPerDeg = std::numbers::pi / 180.0;
    for (Eigen::Index c = 0; c < ncoord; ++c)
      if (out.translational[static_cast<size_t>(c)] == 0 && rows > 0) out.values.col(c) *= kRadPerDeg;
    out.converted_to_radians = true;
  }
  return out;
}

CoordinateTrial read_mot(const std::filesystem::path& path, const MotReadOptions& options) {
  return parse_mot(motion_detail::read_whole_file(path), path.string(), options);
}

}  // namespace msk::io
