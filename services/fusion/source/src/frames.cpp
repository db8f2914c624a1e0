#include <fusion/source/frames.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace msk::fusion::source {

wire::MarkerSet make_marker_set(const io::MarkerTrial& trial, const std::string& subject, const std::string& source) {
  return {.subject = subject, .names = trial.marker_names, .frame_rate_hz = trial.frame_rate_hz, .source = source};
}

void check_shape(const io::MarkerTrial& t) {
  const std::string where = "marker trial '" + t.source + "': ";
  const auto frames = t.frame_count();
  const auto markers = t.marker_count();
  if (frames <= 0) throw std::invalid_argument(where + "no frames");
  if (markers <= 0) throw std::invalid_argument(where + "no markers");
  if (t.positions_m.cols() != 3 * markers)
    throw std::invalid_argument(where + std::to_string(t.positions_m.cols()) + " position columns for " +
                                std::to_string(markers) + " markers");
  if (t.valid.size() != static_cast<size_t>(frames * markers))
    throw std::invalid_argument(where + std::to_string(t.valid.size()) + " valid flags for " + std::to_string(frames) +
                                " frames x " + std::to_string(markers) + " markers");
  if (!(std::isfinite(t.frame_rate_hz) && t.frame_rate_hz > 0))
    throw std::invalid_argument(where + "frame rate " + std::to_string(t.frame_rate_hz) + " Hz is not positive");
}

FrameCounts fill_marker_frame(const io::MarkerTrial& trial, int64_t row, const std::string& subject,
                              uint64_t frame_index, int64_t stamp_ns, wire::MarkerFrame& frame) {
  if (row < 0 || row >= trial.frame_count())
    throw std::out_of_range("marker trial '" + trial.source + "': row " + std::to_string(row) + " is not one of its " +
                            std::to_string(trial.frame_count()) + " frames");
  const auto markers = static_cast<size_t>(trial.marker_count());
  frame.subject = subject;
  frame.header = {.frame_index = frame_index, .source_stamp_ns = stamp_ns, .model_revision = 0};
  frame.positions.assign(3 * markers, 0.0f);
  frame.valid.assign(markers, false);
  FrameCounts counts;
  const double* p = trial.positions_m.row(row).data();
  const uint8_t* v = trial.valid.data() + static_cast<size_t>(row) * markers;
  constexpr double kFloatMax = std::numeric_limits<float>::max();
  for (size_t m = 0; m < markers; ++m) {
    if (v[m] == 0) {
      ++counts.gaps;
      continue;
    }
    bool ok = true;
    for (size_t k = 0; k < 3; ++k) ok = ok && std::isfinite(p[3 * m + k]) && std::abs(p[3 * m + k]) <= kFloatMax;
    if (!ok) {
      ++counts.gaps;
      ++counts.sanitised;
      continue;
    }
    for (size_t k = 0; k < 3; ++k) frame.positions[3 * m + k] = static_cast<float>(p[3 * m + k]);
    frame.valid[m] = true;
  }
  return counts;
}

}  // namespace msk::fusion::source
