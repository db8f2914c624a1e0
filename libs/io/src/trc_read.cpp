// TRC reader: header lines, names row, coordinate row, data rows (see io/trc.hpp).
#include <io/error.hpp>
#include <io/trc.hpp>

#include "motion_text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace msk::io {

using motion_detail::LineCursor;
using motion_detail::parse_double;
using motion_detail::parse_int;
using motion_detail::quote_cell;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int64_t kMaxFrame = int64_t{1} << 53;  // frame numbers beyond this are not plausible

/// Everything the row loop needs, plus the result being built.
struct TrcParser {
  const std::string& file;
  const TrcReadOptions& options;
  LineCursor cursor;
  TrcReadResult out;
  double units_per_metre = 1000.0;
  uint64_t header_line = 3;  // line of the header values

  [[noreturn]] void fail(uint64_t line, const std::string& reason) const {
    throw ParseError(file, Position::line, line, reason);
  }
  void warn(uint64_t line, const std::string& what) {
    out.warnings.push_back(file + ":line " + std::to_string(line) + ": " + what);
  }
  std::string_view next_line(const char* expected) {
    std::string_view line;
    if (!cursor.next(line)) fail(cursor.line_number() + 1, std::string("unexpected end of file: expected ") + expected);
    return line;
  }
};

void parse_first_line(TrcParser& p) {
  std::string_view line = p.next_line("the PathFileType line");
  if (line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // UTF-8 byte order mark
  const auto cells = motion_detail::split_cells(line);
  if (cells.empty() || motion_detail::to_lower(cells[0]) != "pathfiletype")
    p.fail(1, "not a TRC file: the first line must start with PathFileType");
  p.out.header.path_file_type = cells.size() > 1 ? std::string(cells[1]) : std::string();
  if (cells.size() > 3) p.out.header.file_name = std::string(cells.back());
  if (p.out.header.path_file_type != "4")
    p.warn(1, "PathFileType " + quote_cell(p.out.header.path_file_type) + ", expected 4");
}

std::optional<int64_t> header_count(TrcParser& p, const std::map<std::string, std::string_view>& kv,
                                    const std::string& key) {
  const auto it = kv.find(motion_detail::to_lower(key));
  if (it == kv.end() || it->second.empty()) return std::nullopt;
  if (const auto v = parse_int(it->second)) return v;
  const auto d = parse_double(it->second);  // "151.00" happens
  if (d && std::isfinite(*d) && *d == std::floor(*d) && std::fabs(*d) < 9.0e15) return static_cast<int64_t>(*d);
  p.warn(p.header_line, key + " " + quote_cell(it->second) + " is not an integer; ignored");
  return std::nullopt;
}

void parse_header(TrcParser& p) {
  const auto keys = motion_detail::split_cells(p.next_line("the header keys line"));
  const auto values = motion_detail::split_cells(p.next_line("the header values line"));
  p.header_line = p.cursor.line_number();
  std::map<std::string, std::string_view> kv;
  for (size_t i = 0; i < keys.size(); ++i) kv[motion_detail::to_lower(keys[i])] = i < values.size() ? values[i] : "";
  auto number = [&](const char* key) -> std::optional<double> {
    const auto it = kv.find(motion_detail::to_lower(key));
    if (it == kv.end() || it->second.empty()) return std::nullopt;
    return parse_double(it->second);
  };
  TrcHeader& h = p.out.header;
  const auto rate = number("DataRate");
  if (!rate || !std::isfinite(*rate) || *rate <= 0.0)
    p.fail(p.header_line, "DataRate is missing or not a positive number (keys line: " + std::to_string(keys.size()) +
                              " keys, values line: " + std::to_string(values.size()) + ")");
  h.data_rate_hz = *rate;
  const auto cam = number("CameraRate");
  h.camera_rate_hz = (cam && std::isfinite(*cam) && *cam > 0.0) ? *cam : h.data_rate_hz;
  const auto orig = number("OrigDataRate");
  h.orig_data_rate_hz = (orig && std::isfinite(*orig)) ? *orig : 0.0;
  h.num_frames = header_count(p, kv, "NumFrames");
  h.num_markers = header_count(p, kv, "NumMarkers");
  h.orig_data_start_frame = header_count(p, kv, "OrigDataStartFrame");
  h.orig_num_frames = header_count(p, kv, "OrigNumFrames");
  const auto units = kv.find("units");
  if (units == kv.end() || units->second.empty()) {
    p.warn(p.header_line, "no Units in the header; millimetres assumed");
    h.units = "mm";
  } else {
    h.units = std::string(units->second);
  }
  const auto upm = motion_detail::units_per_metre(h.units);
  if (!upm) p.fail(p.header_line, "unknown Units " + quote_cell(h.units) + " (expected mm, cm or m)");
  p.units_per_metre = *upm;
}

std::vector<std::string> parse_names(TrcParser& p) {
  const std::string_view line = p.next_line("the marker names line");
  std::vector<std::string_view> cells;
  if (line.find('\t') != std::string_view::npos) {
    cells = motion_detail::split_tabs(line);
    for (auto& c : cells) c = motion_detail::trim(c);
  } else {
    cells = motion_detail::split_whitespace(line);
  }
  if (cells.empty() || motion_detail::to_lower(cells[0]).rfind("frame", 0) != 0)
    p.fail(p.cursor.line_number(), "expected the names line starting with Frame#, found " +
                                       quote_cell(cells.empty() ? std::string_view() : cells[0]));
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (size_t i = 2; i < cells.size(); ++i) {
    if (cells[i].empty()) continue;
    names.emplace_back(cells[i]);
    if (!seen.insert(names.back()).second)
      p.warn(p.cursor.line_number(), "duplicate marker name " + quote_cell(cells[i]));
  }
  if (names.empty()) p.fail(p.cursor.line_number(), "no marker names on the names line");
  return names;
}

/// The data rows read so far.
struct RowSink {
  std::vector<double> coords;  // row-major frames × 3M, metres
  std::vector<uint8_t> valid;
  std::vector<int64_t> frame_numbers;
  std::vector<double> times;
};

void parse_row(TrcParser& p, std::string_view line, size_t markers, RowSink& sink) {
  const uint64_t ln = p.cursor.line_number();
  std::vector<std::string_view> cells;
  if (line.find('\t') != std::string_view::npos) {
    cells = motion_detail::split_tabs(line);
    for (auto& c : cells) c = motion_detail::trim(c);
    while (!cells.empty() && cells.back().empty()) cells.pop_back();
  } else {
    cells = motion_detail::split_whitespace(line);
  }
  if (cells.size() < 2) p.fail(ln, "a data row needs at least a frame number and a time");
  if (cells.size() > 2 + 3 * markers)
    p.fail(ln, "row holds " + std::to_string(cells.size()) + " cells, more than Frame#, Time and 3 x " +
                   std::to_string(markers) + " marker coordinates");
  auto frame = parse_int(cells[0]);
  if (!frame) {
    const auto d = parse_double(cells[0]);
    if (d && std::isfinite(*d) && *d == std::floor(*d) && std::fabs(*d) < 9.0e15) frame = static_cast<int64_t>(*d);
  }
  if (!frame) p.fail(ln, "frame number " + quote_cell(cells[0]) + " is not an integer");
  if (*frame > kMaxFrame || *frame < -kMaxFrame)
    p.fail(ln, "frame number " + quote_cell(cells[0]) + " is out of range");
  const auto time = parse_double(cells[1]);
  if (!time || !std::isfinite(*time)) p.fail(ln, "time " + quote_cell(cells[1]) + " is not a finite number");
  sink.frame_numbers.push_back(*frame);
  sink.times.push_back(*time);
  for (size_t m = 0; m < markers; ++m) {
    double xyz[3] = {kNaN, kNaN, kNaN};
    int present = 0;
    for (size_t k = 0; k < 3; ++k) {
      const size_t idx = 2 + 3 * m + k;
      if (idx >= cells.size() || cells[idx].empty()) continue;
      const auto v = parse_double(cells[idx]);
      if (!v)
        p.fail(ln, "coordinate " + quote_cell(cells[idx]) + " of marker " + std::to_string(m + 1) + " is not a number");
      if (std::isnan(*v)) continue;
      if (!std::isfinite(*v)) p.fail(ln, "coordinate of marker " + std::to_string(m + 1) + " is infinite");
      xyz[k] = *v / p.units_per_metre;
      ++present;
    }
    if (present != 3 && present != 0)
      p.fail(ln, "marker " + std::to_string(m + 1) + " has " + std::to_string(present) +
                     " of 3 coordinates (a gap leaves all three blank or NaN)");
    sink.coords.insert(sink.coords.end(), xyz, xyz + 3);
    sink.valid.push_back(present == 3 ? 1 : 0);
  }
}

}  // namespace

TrcReadResult parse_trc(std::string_view text, const std::string& source_name, const TrcReadOptions& options) {
  TrcParser p{source_name, options, LineCursor(text), {}};
  parse_first_line(p);
  parse_header(p);
  const std::vector<std::string> names = parse_names(p);
  const uint64_t names_line = p.cursor.line_number();
  const size_t markers = names.size();
  RowSink sink;
  // Memory guard: short rows (missing trailing cells are gaps) must not turn a small input
  // into a huge trial. Legitimate files spend at least a tab per coordinate.
  const uint64_t max_cells = 8 * static_cast<uint64_t>(text.size()) + 65536;
  std::string_view line;
  bool coordinate_row_seen = false;
  while (p.cursor.next(line)) {
    if (motion_detail::is_blank(line)) continue;
    if (!coordinate_row_seen && sink.times.empty()) {
      coordinate_row_seen = true;
      const auto cells = motion_detail::split_cells(line);
      if (!parse_double(cells[0])) {  // the X1 Y1 Z1 row
        const auto labels =
            static_cast<size_t>(std::count_if(cells.begin(), cells.end(), [](auto c) { return !c.empty(); }));
        if (labels != 3 * markers)
          p.warn(p.cursor.line_number(), "coordinate labels row holds " + std::to_string(labels) + " labels for " +
                                             std::to_string(markers) + " markers");
        continue;
      }
      p.warn(p.cursor.line_number(), "no X1 Y1 Z1 row: data starts right after the names");
    }
    if ((sink.times.size() + 1) * markers > max_cells)
      p.fail(p.cursor.line_number(), "rows too short for " + std::to_string(markers) + " markers (input too small)");
    parse_row(p, line, markers, sink);
  }
  TrcReadResult& out = p.out;
  const auto frames = static_cast<Eigen::Index>(sink.times.size());
  const auto m = static_cast<Eigen::Index>(markers);
  auto check_count = [&](const std::optional<int64_t>& claimed, int64_t actual, const char* what) {
    if (!claimed || *claimed == actual) return;
    const std::string msg = std::string(what) + " in the header is " + std::to_string(*claimed) +
                            " but the file holds " + std::to_string(actual);
    if (options.strict_counts) p.fail(p.header_line, msg);
    p.warn(p.header_line, msg + "; the data is used");
  };
  check_count(out.header.num_markers, m, "NumMarkers");
  check_count(out.header.num_frames, frames, "NumFrames");
  for (size_t i = 1; i < sink.frame_numbers.size(); ++i) {
    if (sink.frame_numbers[i] != sink.frame_numbers[i - 1] + 1) {
      p.warn(names_line, "frame numbers are not consecutive (frame " + std::to_string(sink.frame_numbers[i]) +
                             " follows " + std::to_string(sink.frame_numbers[i - 1]) + ")");
      break;
    }
  }
  for (size_t i = 1; i < sink.times.size(); ++i) {
    if (!(sink.times[i] > sink.times[i - 1])) {
      p.warn(names_line, "times do not increase (row " + std::to_string(i + 1) + ")");
      break;
    }
  }
  MarkerTrial& t = out.trial;
  t.marker_names = names;
  t.frame_rate_hz = out.header.data_rate_hz;
  t.source = source_name;
  // Without rows the header's OrigDataStartFrame is the best first frame, when plausible.
  const int64_t header_first = out.header.orig_data_start_frame.value_or(1);
  t.first_frame = !sink.frame_numbers.empty()                                 ? sink.frame_numbers[0]
                  : (header_first <= kMaxFrame && header_first >= -kMaxFrame) ? header_first
                                                                              : 1;
  t.times_s = std::move(sink.times);
  t.positions_m = Eigen::Map<const MarkerPositions>(sink.coords.data(), frames, 3 * m);
  t.valid = std::move(sink.valid);
  return std::move(out);
}

TrcReadResult read_trc(const std::filesystem::path& path, const TrcReadOptions& options) {
  const std::string text = motion_detail::read_whole_file(path);
  return parse_trc(text, path.string(), options);
}

std::optional<double> metres_per_unit(std::string_view units) {
  const auto upm = motion_detail::units_per_metre(units);
  if (!upm) return std::nullopt;
  return 1.0 / *upm;
}

}  // namespace msk::io
