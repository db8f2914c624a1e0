#pragma once
/// \file Marker trial rows as wire samples: the marker set and one MarkerFrame per row, with
/// gaps sanitised (never a NaN, never a non-finite value in a valid slot).
#include <io/marker_trial.hpp>
#include <wire/types.hpp>

#include <cstdint>
#include <string>

namespace msk::fusion::source {

/// The MarkerSet of a trial: its marker names in column order and its rate.
wire::MarkerSet make_marker_set(const io::MarkerTrial& trial, const std::string& subject, const std::string& source);

/// What building one frame found.
struct FrameCounts {
  uint32_t gaps = 0;  ///< markers sent invalid (gaps of the trial and sanitised ones)
  uint32_t sanitised =
      0;  ///< markers flagged valid whose coordinates were not finite (or overflow float): sent as gaps
};

/// Fills `frame` with row `row` of `trial`: subject, header {frame_index, stamp_ns,
/// model_revision 0}, 3 floats (m) and one valid flag per marker. A gap is sent valid=false
/// at (0, 0, 0); a marker flagged valid whose coordinates are not finite, or do not fit a
/// float, is turned into such a gap and counted as sanitised. Reuses `frame`'s vectors.
/// Preconditions: the trial's arrays are consistent (check_shape).
/// \throws std::out_of_range when `row` is not a row of the trial.
FrameCounts fill_marker_frame(const io::MarkerTrial& trial, int64_t row, const std::string& subject,
                              uint64_t frame_index, int64_t stamp_ns, wire::MarkerFrame& frame);

/// Checks what the stream relies on (not the NaN rules, which fill_marker_frame sanitises):
/// at least one frame and one marker, 3 columns per marker, valid sized frames × markers,
/// a positive finite rate.
/// \throws std::invalid_argument naming trial.source and the problem.
void check_shape(const io::MarkerTrial& trial);

}  // namespace msk::fusion::source
