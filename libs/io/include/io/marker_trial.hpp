#pragma once
/// \file A marker trial: labelled 3D marker trajectories sampled at a fixed rate, as read
/// from TRC and C3D files. Positions are in metres whatever the file's units.
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io {

/// Marker positions, one row per frame; marker m occupies columns 3m, 3m+1, 3m+2 (x, y, z).
using MarkerPositions = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Labelled marker trajectories.
///
/// Gaps: a marker that is missing in a frame has valid = 0 and all three coordinates
/// quiet NaN. A valid marker always has three finite coordinates, so a NaN is never taken
/// for a measurement, and code that ignores `valid` still cannot mistake a gap for a point.
struct MarkerTrial {
  std::vector<std::string> marker_names;  ///< one per marker, in file order
  double frame_rate_hz = 0.0;             ///< sampling rate of the frames
  std::vector<double> times_s;            ///< one time per frame, seconds (as in the file for TRC)
  MarkerPositions positions_m;            ///< frames × (3 · markers), metres
  std::vector<uint8_t> valid;             ///< frames × markers, row-major; 1 = measured, 0 = gap
  std::string source;                     ///< file the trial was read from (or a caller's label)
  int64_t first_frame = 1;                ///< frame number of row 0 in the source (TRC Frame#, C3D first frame)

  /// Number of frames (rows of positions_m).
  Eigen::Index frame_count() const noexcept { return positions_m.rows(); }
  /// Number of markers (names).
  Eigen::Index marker_count() const noexcept { return static_cast<Eigen::Index>(marker_names.size()); }

  /// Sizes the trial for `frames` × `markers`: every position NaN and every marker invalid,
  /// times zero. marker_names is resized (new names empty). Throws std::invalid_argument on
  /// negative sizes.
  void resize(Eigen::Index frames, Eigen::Index markers);

  /// Position (metres) of `marker` in `frame`; NaN coordinates for a gap.
  /// Throws std::out_of_range when either index is out of range.
  Eigen::Vector3d position(Eigen::Index frame, Eigen::Index marker) const;
  /// True when `marker` was measured in `frame`. Throws std::out_of_range on bad indices.
  bool is_valid(Eigen::Index frame, Eigen::Index marker) const;
  /// Stores a measured position (metres) and marks it valid. Throws std::out_of_range on bad
  /// indices and std::invalid_argument when a coordinate is not finite.
  void set_position(Eigen::Index frame, Eigen::Index marker, const Eigen::Vector3d& p_m);
  /// Marks `marker` missing in `frame` (coordinates NaN). Throws std::out_of_range on bad indices.
  void set_gap(Eigen::Index frame, Eigen::Index marker);
  /// Index of the first marker named exactly `name`, or nullopt.
  std::optional<Eigen::Index> marker_index(std::string_view name) const;

  /// Checks the invariants: times_s and valid sized to the frames, 3 columns per marker,
  /// finite coordinates for every valid marker, NaN for every gap, finite times, and a
  /// finite non-negative rate. Throws std::invalid_argument naming the first violation.
  void check() const;
};

}  // namespace msk::io
