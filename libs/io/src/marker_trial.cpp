#include <io/marker_trial.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace msk::io {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string where(Eigen::Index frame, Eigen::Index marker) {
  return "frame " + std::to_string(frame) + ", marker " + std::to_string(marker);
}
}  // namespace

void MarkerTrial::resize(Eigen::Index frames, Eigen::Index markers) {
  if (frames < 0 || markers < 0) throw std::invalid_argument("MarkerTrial::resize: negative size");
  marker_names.resize(static_cast<size_t>(markers));
  times_s.assign(static_cast<size_t>(frames), 0.0);
  positions_m.setConstant(frames, 3 * markers, kNaN);
  valid.assign(static_cast<size_t>(frames * markers), 0);
}

namespace {
void check_index(const MarkerTrial& t, Eigen::Index frame, Eigen::Index marker, const char* fn) {
  if (frame < 0 || frame >= t.frame_count() || marker < 0 || marker >= t.marker_count())
    throw std::out_of_range(std::string("MarkerTrial::") + fn + ": " + where(frame, marker) + " out of range (" +
                            std::to_string(t.frame_count()) + " frames, " + std::to_string(t.marker_count()) +
                            " markers)");
}
}  // namespace

Eigen::Vector3d MarkerTrial::position(Eigen::Index frame, Eigen::Index marker) const {
  check_index(*this, frame, marker, "position");
  return positions_m.block<1, 3>(frame, 3 * marker).transpose();
}

bool MarkerTrial::is_valid(Eigen::Index frame, Eigen::Index marker) const {
  check_index(*this, frame, marker, "is_valid");
  return valid[static_cast<size_t>(frame * marker_count() + marker)] != 0;
}

void MarkerTrial::set_position(Eigen::Index frame, Eigen::Index marker, const Eigen::Vector3d& p_m) {
  check_index(*this, frame, marker, "set_position");
  if (!p_m.allFinite())
    throw std::invalid_argument("MarkerTrial::set_position: non-finite coordinate at " + where(frame, marker));
  positions_m.block<1, 3>(frame, 3 * marker) = p_m.transpose();
  valid[static_cast<size_t>(frame * marker_count() + marker)] = 1;
}

void MarkerTrial::set_gap(Eigen::Index frame, Eigen::Index marker) {
  check_index(*this, frame, marker, "set_gap");
  positions_m.block<1, 3>(frame, 3 * marker).setConstant(kNaN);
  valid[static_cast<size_t>(frame * marker_count() + marker)] = 0;
}

std::optional<Eigen::Index> MarkerTrial::marker_index(std::string_view name) const {
  for (size_t i = 0; i < marker_names.size(); ++i)
    if (marker_names[i] == name) return static_cast<Eigen::Index>(i);
  return std::nullopt;
}

void MarkerTrial::check() const {
  const std::string ctx = "MarkerTrial" + (source.empty() ? std::string() : " (" + source + ")") + ": ";
  const Eigen::Index frames = frame_count();
  const Eigen::Index markers = marker_count();
  if (positions_m.cols() != 3 * markers)
    throw std::invalid_argument(ctx + std::to_string(positions_m.cols()) + " position columns for " +
                                std::to_string(markers) + " markers");
  if (times_s.size() != static_cast<size_t>(frames))
    throw std::invalid_argument(ctx + std::to_string(times_s.size()) + " times for " + std::to_string(frames) +
                                " frames");
  if (valid.size() != static_cast<size_t>(frames * markers))
    throw std::invalid_argument(ctx + "valid has " + std::to_string(valid.size()) + " entries, expected " +
                                std::to_string(frames * markers));
  if (!std::isfinite(frame_rate_hz) || frame_rate_hz < 0.0)
    throw std::invalid_argument(ctx + "frame rate is not a finite non-negative number");
  for (Eigen::Index f = 0; f < frames; ++f) {
    if (!std::isfinite(times_s[static_cast<size_t>(f)]))
      throw std::invalid_argument(ctx + "time of frame " + std::to_string(f) + " is not finite");
    for (Eigen::Index m = 0; m < markers; ++m) {
      const auto p = positions_m.block<1, 3>(f, 3 * m);
      const bool ok = valid[static_cast<size_t>(f * markers + m)] != 0;
      if (ok && !p.allFinite())
        throw std::invalid_argument(ctx + "valid marker with a non-finite coordinate at " + where(f, m));
      if (!ok && !p.array().isNaN().all())
        throw std::invalid_argument(ctx + "gap without NaN coordinates at " + where(f, m));
    }
  }
}

}  // namespace msk::io
