// OpenSim 4 .mot writer (see io/mot.hpp).
#include <io/error.hpp>
#include <io/mot.hpp>
#include "file_write.hpp"

#include "motion_text.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <stdexcept>

namespace msk::io {

namespace {

using motion_detail::to_lower;
using motion_detail::trim;

std::string format_number(double v, int digits) {
  if (digits == 0) return motion_detail::format_shortest(v);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

bool has_line_break(std::string_view s) { return s.find_first_of("\r\n") != std::string_view::npos; }

void check_column_name(const std::string& name) {
  if (name.empty() || name.find_first_of(" \t\r\n\v\f") != std::string::npos)
    throw std::invalid_argument("format_mot: column name '" + name + "' is empty or holds whitespace");
  if (to_lower(name) == "time") throw std::invalid_argument("format_mot: a coordinate column is named 'time'");
}

std::string name_line(const CoordinateTrial& trial, const MotWriteOptions& options) {
  std::string name(trim(!options.name.empty() ? options.name : trial.name));
  if (name.empty()) name = "Coordinates";
  if (has_line_break(name) || name.find('=') != std::string::npos || to_lower(name) == "endheader")
    throw std::invalid_argument("format_mot: the name line '" + name +
                                "' holds '=' or a line break, or is 'endheader'");
  const auto words = motion_detail::split_whitespace(name);
  if (words.size() == 2 && (to_lower(words[0]) == "datarows" || to_lower(words[0]) == "datacolumns"))
    throw std::invalid_argument("format_mot: the name line '" + name + "' would read as a SIMM header count");
  return name;
}

bool is_written_key(const std::string& key) {
  const std::string k = to_lower(trim(key));
  return k == "version" || k == "nrows" || k == "ncolumns" || k == "indegrees";
}

}  // namespace

std::string format_mot(const CoordinateTrial& trial, const MotWriteOptions& options) {
  if (options.significant_digits < 0 || options.significant_digits > 17)
    throw std::invalid_argument("format_mot: significant_digits must be 0..17");
  const Eigen::Index rows = trial.row_count();
  const Eigen::Index cols = trial.column_count();
  const std::string where = trial.source.empty() ? std::string("format_mot") : "format_mot (" + trial.source + ")";
  if (static_cast<Eigen::Index>(trial.names.size()) != cols)
    throw std::invalid_argument(where + ": " + std::to_string(trial.names.size()) + " column names for " +
                                std::to_string(cols) + " value columns");
  if (static_cast<Eigen::Index>(trial.times_s.size()) != rows)
    throw std::invalid_argument(where + ": " + std::to_string(trial.times_s.size()) + " times for " +
                                std::to_string(rows) + " rows");
  if (!trial.translational.empty() && trial.translational.size() != trial.names.size())
    throw std::invalid_argument(where + ": " + std::to_string(trial.translational.size()) +
                                " translational flags for " + std::to_string(cols) + " columns");
  for (const auto& n : trial.names) check_column_name(n);
  for (size_t r = 0; r < trial.times_s.size(); ++r)
    if (!std::isfinite(trial.times_s[r]))
      throw std::invalid_argument(where + ": the time of row " + std::to_string(r + 1) + " is not finite");

  // Per column: the factor from the trial's unit to the written one.
  const bool source_degrees = trial.in_degrees_source && !trial.converted_to_radians;
  double factor = 1.0;
  if (source_degrees && !options.in_degrees) factor = std::numbers::pi / 180.0;
  if (!source_degrees && options.in_degrees) factor = 180.0 / std::numbers::pi;
  std::vector<double> scale(static_cast<size_t>(cols), 1.0);
  for (size_t c = 0; c < scale.size(); ++c) {
    const bool translational =
        trial.translational.empty() ? is_translational_coordinate_name(trial.names[c]) : trial.translational[c] != 0;
    if (!translational) scale[c] = factor;
  }

  std::string out;
  out.reserve(static_cast<size_t>(128 + rows * (cols + 1) * 12));
  out += name_line(trial, options) + "\n";
  out += "version=1\n";
  out += "nRows=" + std::to_string(rows) + "\n";
  out += "nColumns=" + std::to_string(cols + 1) + "\n";
  out += options.in_degrees ? "inDegrees=yes\n" : "inDegrees=no\n";
  if (options.keep_header) {
    for (const auto& [key, value] : trial.header) {
      if (is_written_key(key)) continue;
      const std::string k(trim(key));
      if (k.empty() || has_line_break(key) || has_line_break(value) || k.find('=') != std::string::npos)
        throw std::invalid_argument(where + ": header key '" + key + "' or its value holds a line break or '='");
      out += k + "=" + std::string(trim(value)) + "\n";
    }
  }
  for (const auto& line : options.description) {
    if (has_line_break(line) || line.find('=') != std::string::npos || to_lower(trim(line)) == "endheader")
      throw std::invalid_argument(where + ": description line '" + line +
                                  "' holds '=' or a line break, or is 'endheader'");
    out += line + "\n";
  }
  out += "endheader\n";
  out += "time";
  for (const auto& n : trial.names) out += "\t" + n;
  out += "\n";
  const int digits = options.significant_digits;
  for (Eigen::Index r = 0; r < rows; ++r) {
    out += format_number(trial.times_s[static_cast<size_t>(r)], digits);
    for (Eigen::Index c = 0; c < cols; ++c) {
      out += '\t';
      const double s = scale[static_cast<size_t>(c)];
      const double v = trial.values(r, c);
      out += format_number(s == 1.0 ? v : v * s, digits);
    }
    out += '\n';
  }
  return out;
}

void write_mot(const std::filesystem::path& path, const CoordinateTrial& trial, const MotWriteOptions& options) {
  const std::string text = format_mot(trial, options);
  detail::write_file(path, text);
}

}  // namespace msk::io
