// Patient landmarks from the averaged frames of a static trial (see scaling/patient_landmarks.hpp).
#include <scaling/patient_landmarks.hpp>

#include <cmath>
#include <set>
#include <stdexcept>

namespace msk::scaling {

namespace {

std::string trial_name(const io::MarkerTrial& trial) {
  return trial.source.empty() ? std::string("static trial") : trial.source;
}

[[noreturn]] void fail(const io::MarkerTrial& trial, const std::string& reason) {
  throw std::invalid_argument(trial_name(trial) + ": " + reason);
}

// The trial may come from the bus or a caller, not only from our readers: check the sizes the
// loops below index with, so a malformed trial is an error rather than an out-of-bounds read.
void check_shape(const io::MarkerTrial& trial) {
  const Eigen::Index frames = trial.frame_count();
  const Eigen::Index markers = trial.marker_count();
  if (trial.positions_m.cols() != 3 * markers)
    fail(trial, "positions have " + std::to_string(trial.positions_m.cols()) + " columns for " +
                    std::to_string(markers) + " markers");
  if (trial.valid.size() != static_cast<size_t>(frames * markers))
    fail(trial, "validity flags sized " + std::to_string(trial.valid.size()) + ", expected frames x markers");
}

// The half-open row range [first, last) to average.
std::pair<Eigen::Index, Eigen::Index> frame_range(const io::MarkerTrial& trial, const StaticTrialOptions& options) {
  const int64_t frames = trial.frame_count();
  if (options.first_frame < 0 || options.first_frame >= frames)
    fail(trial, "first frame " + std::to_string(options.first_frame) + " outside the " + std::to_string(frames) +
                    " frames of the trial");
  if (options.frame_count < 0) fail(trial, "negative frame count " + std::to_string(options.frame_count));
  const int64_t count = options.frame_count == 0 ? frames - options.first_frame : options.frame_count;
  // Compared as a difference: first_frame + frame_count could overflow for hostile values.
  if (count > frames - options.first_frame)
    fail(trial, "frames " + std::to_string(options.first_frame) + " + " + std::to_string(count) + " exceed the " +
                    std::to_string(frames) + " frames of the trial");
  return {options.first_frame, options.first_frame + count};
}

// A mapping entry must describe a usable landmark before any averaging is done.
void check_mapping(const io::MarkerTrial& trial, const std::vector<MarkerMapping>& mapping) {
  if (mapping.empty()) fail(trial, "empty marker mapping");
  std::set<std::string> landmarks;
  for (const auto& m : mapping) {
    if (m.landmark.empty()) fail(trial, "mapping of marker '" + m.marker + "' names no landmark");
    if (!landmarks.insert(m.landmark).second) fail(trial, "landmark '" + m.landmark + "' mapped twice");
    if (!(m.weight > 0) || !std::isfinite(m.weight)) fail(trial, "landmark '" + m.landmark + "': weight must be > 0");
    if (!(m.skin_offset_m >= 0) || !std::isfinite(m.skin_offset_m))
      fail(trial, "landmark '" + m.landmark + "': skin offset must be finite and >= 0");
  }
}

// Mean of the valid samples of `marker` in rows [first, last). A sample flagged valid with a
// non-finite coordinate breaks the MarkerTrial invariant; it is refused rather than averaged
// into a NaN that would look like a landmark.
Eigen::Vector3d mean_position(const io::MarkerTrial& trial, Eigen::Index marker, const std::string& name,
                              std::pair<Eigen::Index, Eigen::Index> rows, double min_valid_fraction) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Index used = 0;
  const Eigen::Index markers = trial.marker_count();
  for (Eigen::Index f = rows.first; f < rows.second; ++f) {
    if (trial.valid[static_cast<size_t>(f * markers + marker)] == 0) continue;
    const Eigen::Vector3d p = trial.positions_m.row(f).segment<3>(3 * marker).transpose();
    if (!p.allFinite())
      fail(trial, "marker '" + name + "' is flagged valid but not finite in row " + std::to_string(f));
    sum += p;
    ++used;
  }
  const auto averaged = static_cast<double>(rows.second - rows.first);
  if (used == 0 || static_cast<double>(used) < min_valid_fraction * averaged)
    fail(trial, "marker '" + name + "' is valid in " + std::to_string(used) + " of the " +
                    std::to_string(rows.second - rows.first) + " frames averaged (at least " +
                    std::to_string(static_cast<int>(std::ceil(min_valid_fraction * 100))) + "% required)");
  return sum / static_cast<double>(used);
}

}  // namespace

PatientLandmarks landmarks_from_static_trial(const io::MarkerTrial& trial, const std::vector<MarkerMapping>& mapping,
                                             const StaticTrialOptions& options) {
  if (!(options.min_valid_fraction >= 0 && options.min_valid_fraction <= 1))
    fail(trial, "min_valid_fraction must be in [0, 1]");
  check_shape(trial);
  check_mapping(trial, mapping);
  const auto rows = frame_range(trial, options);
  PatientLandmarks out;
  out.source = trial_name(trial);
  for (const auto& m : mapping) {
    const auto index = trial.marker_index(m.marker);
    if (!index) fail(trial, "marker '" + m.marker + "' (for landmark '" + m.landmark + "') is not in the trial");
    PatientLandmark l;
    l.name = m.landmark;
    l.position = mean_position(trial, *index, m.marker, rows, options.min_valid_fraction);
    l.kind = m.kind;
    l.skin_offset_m = m.skin_offset_m;
    l.weight = m.weight;
    out.landmarks.push_back(std::move(l));
  }
  return out;
}

}  // namespace msk::scaling
