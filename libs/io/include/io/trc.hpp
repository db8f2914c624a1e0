#pragma once
/// \file TRC marker files (PathFileType 4, the OpenSim / Motion Analysis text format):
/// reading with header checks and gap handling, and writing.
///
/// Layout read: line 1 `PathFileType 4 (X/Y/Z) <name>`; line 2 the header keys (DataRate
/// CameraRate NumFrames NumMarkers Units OrigDataRate OrigDataStartFrame OrigNumFrames, any
/// order); line 3 their values; line 4 `Frame# Time <name> ...` (a name every third column,
/// or consecutive names); line 5 the `X1 Y1 Z1 ...` row (optional); then one row per frame:
/// frame number, time in seconds, x y z per marker. Cells are tab-separated (runs of spaces
/// when a line holds no tab); trailing tabs, blank lines and CRLF endings are accepted. A marker
/// whose three coordinates are all blank or NaN is a gap (missing trailing cells too); a marker
/// with only one or two of its coordinates is malformed.
#include <io/error.hpp>
#include <io/marker_trial.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io {

/// The header values of a TRC file, as written (counts are the header's claims).
struct TrcHeader {
  std::string path_file_type;                    ///< second cell of line 1, "4" normally
  std::string file_name;                         ///< last cell of line 1 (may be empty)
  double data_rate_hz = 0.0;                     ///< DataRate
  double camera_rate_hz = 0.0;                   ///< CameraRate (DataRate when absent)
  std::optional<int64_t> num_frames;             ///< NumFrames as claimed
  std::optional<int64_t> num_markers;            ///< NumMarkers as claimed
  std::string units;                             ///< Units as written ("mm", "m", "cm")
  double orig_data_rate_hz = 0.0;                ///< OrigDataRate (0 when absent)
  std::optional<int64_t> orig_data_start_frame;  ///< OrigDataStartFrame
  std::optional<int64_t> orig_num_frames;        ///< OrigNumFrames
};

/// Options of read_trc / parse_trc.
struct TrcReadOptions {
  /// When true a header count (NumFrames, NumMarkers) that disagrees with the data is a
  /// ParseError; when false (default) the data is trusted and the mismatch is a warning.
  bool strict_counts = false;
};

/// A TRC file read: the trial (metres), its header and what did not add up.
struct TrcReadResult {
  MarkerTrial trial;
  TrcHeader header;
  /// Human-readable notes on tolerated inconsistencies (header counts that disagree with the
  /// data, non-consecutive frame numbers, ...), each naming the file and line.
  std::vector<std::string> warnings;
};

/// Reads a TRC file. Coordinates are converted from the header's Units (mm, cm or m) to
/// metres; times are taken from the Time column as written.
/// Throws IoError when the file cannot be read and ParseError (file, line) when it is not a
/// well-formed TRC file: missing header lines, a DataRate that is not a positive number,
/// unknown units, a non-numeric cell, a non-finite time or coordinate other than NaN, a marker
/// with one or two of its three coordinates, more values in a row than markers, no marker
/// names, or (with strict_counts) header counts that disagree with the data.
TrcReadResult read_trc(const std::filesystem::path& path, const TrcReadOptions& options = {});

/// As read_trc, on text already in memory; `source_name` names the input in errors and in
/// trial.source. Throws ParseError only.
TrcReadResult parse_trc(std::string_view text, const std::string& source_name, const TrcReadOptions& options = {});

/// Options of write_trc / format_trc.
struct TrcWriteOptions {
  /// Units of the written coordinates: "mm" (default), "cm" or "m".
  std::string units = "mm";
  /// Significant digits of coordinates and times; 0 (default) writes the shortest text that
  /// reads back as exactly the same double, so that a trial in metres written in "m" reads
  /// back bit-identical (in mm or cm within one rounding of the unit conversion).
  int significant_digits = 0;
  /// Text written for each coordinate of a gap: empty cells by default ("NaN" also reads back).
  std::string gap_text;
  /// CameraRate written; 0 (default) writes the trial's frame rate.
  double camera_rate_hz = 0.0;
};

/// Formats a trial as TRC text (LF endings, tab-separated, a name every third column, Frame#
/// numbered from trial.first_frame). Throws std::invalid_argument when the trial fails
/// MarkerTrial::check(), its rate is not positive, a marker name holds a tab or line break,
/// the units are not mm/cm/m, or significant_digits is outside 0..17.
std::string format_trc(const MarkerTrial& trial, const TrcWriteOptions& options = {});

/// Writes format_trc(trial, options) to `path` (the file name also goes into line 1).
/// Throws std::invalid_argument as format_trc and IoError when the file cannot be written.
void write_trc(const std::filesystem::path& path, const MarkerTrial& trial, const TrcWriteOptions& options = {});

/// Metres per unit for a TRC/C3D length unit name ("mm", "cm", "m", "dm", case-insensitive,
/// surrounding blanks ignored); nullopt for an unknown name.
std::optional<double> metres_per_unit(std::string_view units);

}  // namespace msk::io
