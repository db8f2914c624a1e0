// TRC writer (see io/trc.hpp).
#include <io/error.hpp>
#include "file_write.hpp"
#include <io/trc.hpp>

#include "motion_text.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace msk::io {

namespace {

std::string format_number(double v, int digits) {
  if (digits == 0) return motion_detail::format_shortest(v);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string format_trc_named(const MarkerTrial& trial, const TrcWriteOptions& options, std::string file_name) {
  for (auto& c : file_name)
    if (c == '\t' || c == '\r' || c == '\n') c = '_';
  trial.check();
  if (!(trial.frame_rate_hz > 0.0)) throw std::invalid_argument("format_trc: the trial's frame rate must be positive");
  if (options.significant_digits < 0 || options.significant_digits > 17)
    throw std::invalid_argument("format_trc: significant_digits must be 0..17");
  const auto upm = motion_detail::units_per_metre(options.units);
  if (!upm) throw std::invalid_argument("format_trc: units must be mm, cm or m, not '" + options.units + "'");
  for (const auto& name : trial.marker_names)
    if (name.empty() || name.find_first_of("\t\r\n") != std::string::npos || motion_detail::trim(name) != name)
      throw std::invalid_argument("format_trc: marker name '" + name +
                                  "' is empty, holds a tab or line break, or has surrounding blanks");
  if (options.gap_text.find_first_of("\t\r\n") != std::string::npos)
    throw std::invalid_argument("format_trc: gap_text must not hold tabs or line breaks");
  if (trial.first_frame > (int64_t{1} << 53) || trial.first_frame < -(int64_t{1} << 53))
    throw std::invalid_argument("format_trc: first_frame " + std::to_string(trial.first_frame) + " is out of range");
  const int digits = options.significant_digits;
  const Eigen::Index frames = trial.frame_count();
  const Eigen::Index markers = trial.marker_count();
  const double camera = options.camera_rate_hz > 0.0 ? options.camera_rate_hz : trial.frame_rate_hz;
  const std::string rate = format_number(trial.frame_rate_hz, 0);

  std::string out;
  out.reserve(static_cast<size_t>(64 + frames * (16 + markers * 3 * 12)));
  out += "PathFileType\t4\t(X/Y/Z)\t" + file_name + "\n";
  out += "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";
  out += rate + "\t" + format_number(camera, 0) + "\t" + std::to_string(frames) + "\t" + std::to_string(markers) +
         "\t" + motion_detail::to_lower(motion_detail::trim(options.units)) + "\t" + rate + "\t" +
         std::to_string(trial.first_frame) + "\t" + std::to_string(frames) + "\n";
  out += "Frame#\tTime";
  for (const auto& name : trial.marker_names) out += "\t" + name + "\t\t";
  out += "\n\t";
  for (Eigen::Index m = 1; m <= markers; ++m) {
    const std::string n = std::to_string(m);
    out += "\tX" + n + "\tY" + n + "\tZ" + n;
  }
  out += "\n\n";
  for (Eigen::Index f = 0; f < frames; ++f) {
    out += std::to_string(trial.first_frame + f);
    out += '\t';
    out += format_number(trial.times_s[static_cast<size_t>(f)], digits);
    for (Eigen::Index m = 0; m < markers; ++m) {
      const bool ok = trial.valid[static_cast<size_t>(f * markers + m)] != 0;
      for (Eigen::Index k = 0; k < 3; ++k) {
        out += '\t';
        out += ok ? format_number(trial.positions_m(f, 3 * m + k) * *upm, digits) : options.gap_text;
      }
    }
    out += '\n';
  }
  return out;
}

}  // namespace

std::string format_trc(const MarkerTrial& trial, const TrcWriteOptions& options) {
  return format_trc_named(
      trial, options,
      trial.source.empty() ? std::string("trial.trc") : std::filesystem::path(trial.source).filename().string());
}

void write_trc(const std::filesystem::path& path, const MarkerTrial& trial, const TrcWriteOptions& options) {
  const std::string text = format_trc_named(trial, options, path.filename().string());
  detail::write_file(path, text);
}

}  // namespace msk::io
