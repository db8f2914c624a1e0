#pragma once
/// \file OpenSim motion (.mot) and storage (.sto) files of generalized coordinates: reading,
/// and writing OpenSim 4 .mot files (format_mot / write_mot).
///
/// Layout read: header lines up to a line `endheader` — a name line (a line without '='),
/// `key=value` lines (version, nRows, nColumns, inDegrees, DataType, ...; the SIMM-era
/// `datarows N` / `datacolumns N` are also understood) and free text; then the column names
/// (`time` first) and one numeric row per sample. Cells are separated by tabs or spaces;
/// trailing tabs, blank lines and CRLF endings are accepted. The header counts are claims:
/// the data rows are trusted and a disagreement is recorded as a warning.
///
/// Degrees → radians rule (when inDegrees=yes and MotReadOptions::convert_to_radians): every
/// column except the first (time) is rotational and divided by 180/π, unless it is
/// translational. A column is translational when its name, case-insensitively, ends in `_tx`,
/// `_ty` or `_tz`, is `tx`, `ty` or `tz`, contains `translation` (e.g. `pelvis_translation`,
/// `xTranslation`), or is listed in MotReadOptions::translational_columns. Without a model
/// this is a naming rule: a coordinate whose motion type differs from its name must be listed.
#include <io/error.hpp>

#include <Eigen/Core>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io {

/// Samples × columns values, one row per sample.
using CoordinateValues = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Generalized coordinates over time, read from a .mot/.sto file.
struct CoordinateTrial {
  std::string name;                           ///< header name line (may be empty)
  std::vector<std::string> names;             ///< column names after time, in file order
  std::vector<double> times_s;                ///< first column, seconds
  CoordinateValues values;                    ///< rows × names.size(); radians / metres after conversion
  std::vector<uint8_t> translational;         ///< per column: 1 = translation (never converted)
  bool in_degrees_source = false;             ///< the header said inDegrees=yes
  bool converted_to_radians = false;          ///< rotational columns were converted on reading
  std::map<std::string, std::string> header;  ///< every key=value of the header (keys as written)
  std::vector<std::string> warnings;          ///< tolerated inconsistencies, each naming file and line
  std::string source;                         ///< file read (or the caller's label)

  /// Number of samples (rows).
  Eigen::Index row_count() const noexcept { return values.rows(); }
  /// Number of coordinate columns (excluding time).
  Eigen::Index column_count() const noexcept { return values.cols(); }
  /// Index of the column named exactly `column` (time excluded), or nullopt.
  std::optional<Eigen::Index> column_index(std::string_view column) const;
};

/// Options of read_mot / parse_mot.
struct MotReadOptions {
  /// Convert rotational columns from degrees to radians when the header says inDegrees=yes.
  bool convert_to_radians = true;
  /// Extra column names (exact match) treated as translations, beyond the naming rule.
  std::vector<std::string> translational_columns = {};
  /// When false (default) a NaN or infinite value is a ParseError; when true it is kept.
  bool allow_non_finite_values = false;
};

/// True when `column` is a translation by the naming rule of this file's description
/// (`_tx`/`_ty`/`_tz` suffix, `tx`/`ty`/`tz`, or containing `translation`, case-insensitive).
bool is_translational_coordinate_name(std::string_view column);

/// Reads a .mot or .sto file. Throws IoError when it cannot be read and ParseError (file,
/// line) when it is malformed: no `endheader`, no column names, a non-numeric or missing
/// value, a row with more or fewer values than columns, a non-finite time (or value, unless
/// allowed), an inDegrees value other than yes/no.
CoordinateTrial read_mot(const std::filesystem::path& path, const MotReadOptions& options = {});

/// As read_mot, on text already in memory; `source_name` names it in errors. Throws
/// ParseError only.
CoordinateTrial parse_mot(std::string_view text, const std::string& source_name, const MotReadOptions& options = {});

/// Options of write_mot / format_mot.
struct MotWriteOptions {
  /// Write rotational columns in degrees (header inDegrees=yes) instead of radians
  /// (inDegrees=no). The trial's values are taken in the unit it holds: degrees when it was read
  /// from an inDegrees=yes file without conversion (in_degrees_source && !converted_to_radians),
  /// radians otherwise; rotational columns are converted when the two differ. Translational
  /// columns (CoordinateTrial::translational, or the naming rule when that is empty) are never
  /// converted.
  bool in_degrees = false;
  /// Significant digits of times and values; 0 (default) writes the shortest text that reads
  /// back as exactly the same double, so an unconverted column round-trips bit-identical.
  int significant_digits = 0;
  /// The header's name line; empty (default): the trial's name, or "Coordinates" when that is
  /// empty too.
  std::string name = {};
  /// Also write the trial's other header keys (e.g. DataType), alphabetically, after the four
  /// that write_mot always writes (version, nRows, nColumns, inDegrees: those of the trial are
  /// replaced).
  bool keep_header = true;
  /// Free-text lines written after the header keys, before `endheader`, as OpenSim's analyses
  /// describe their results (blank lines allowed). A line may not hold '=' (it would read as a
  /// key) or a line break, nor be `endheader`.
  std::vector<std::string> description = {};
};

/// Formats a trial as OpenSim 4 .mot text (LF endings): the name line, version=1,
/// nRows=<rows>, nColumns=<coordinates + 1>, inDegrees=yes|no, [other header keys],
/// endheader, the column names `time<TAB>name...`, one tab-separated row per sample.
/// read_mot / parse_mot read the text back (convert_to_radians gives radians again).
/// Non-finite values (NaN, inf) are written as "nan"/"inf" (read back with
/// MotReadOptions::allow_non_finite_values).
/// \throws std::invalid_argument naming the offence when the trial is inconsistent (times_s
///   or translational sizes differ from the values, a non-finite time), a column name is
///   empty, holds whitespace or a line break, or is "time", the name line is "endheader" or
///   holds '=' or a line break, a header key or value holds a line break or '=' in the key,
///   or significant_digits is outside 0..17, or a description line holds '=' or a line break or
///   is `endheader`.
std::string format_mot(const CoordinateTrial& trial, const MotWriteOptions& options = {});

/// Writes format_mot(trial, options) to `path`.
/// \throws std::invalid_argument as format_mot; IoError (naming the file) when the file cannot
///   be written.
void write_mot(const std::filesystem::path& path, const CoordinateTrial& trial, const MotWriteOptions& options = {});

}  // namespace msk::io
