#pragma once
/// \file Marker data made worse on purpose, to test how fusion copes with what real capture
/// does: samples lost at random (occlusions) and two markers swapped for a stretch of frames
/// (a labelling error).
#include <io/marker_trial.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace msk::fusion::source {

/// Two markers whose positions trade places over frames [first, first + count) of the trial.
struct MarkerSwap {
  std::string a, b;
  int64_t first = 0;  ///< trial row
  int64_t count = 0;  ///< frames
};

/// What to do to a trial's markers.
struct MarkerPerturbation {
  double drop_fraction = 0;  ///< each present marker sample removed with this probability (0..1)
  uint64_t seed = 1;         ///< of the removal's random draws: the same seed removes the same samples
  std::vector<MarkerSwap> swaps;
};

/// Parses `A,B:FIRST:COUNT` (marker names, first trial row, frames).
/// \throws std::invalid_argument naming the text when it is not of that form.
MarkerSwap parse_marker_swap(const std::string& text);

/// Applies `p` to `trial` (the swaps first, then the removal) and returns one note per step
/// (what was swapped, how many samples were removed of how many).
/// \throws std::invalid_argument for a fraction outside [0, 1], a swap naming a marker the
///   trial lacks or frames outside it.
std::vector<std::string> perturb_markers(io::MarkerTrial& trial, const MarkerPerturbation& p);

}  // namespace msk::fusion::source
