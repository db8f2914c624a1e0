#pragma once
/// \file C3D motion-capture files: 3D point data (markers) with the parameter table.
///
/// Read: the 512-byte header (parameter block pointer, key 0x50), the parameter section
/// (processor byte 84 Intel, 85 DEC, 86 MIPS: little-endian IEEE, little-endian words with
/// VAX F floats, big-endian IEEE), every group and parameter, then the data section at
/// POINT:DATA_START: per frame POINT:USED points (x, y, z, residual word) followed by
/// ANALOG:USED × (ANALOG:RATE / POINT:RATE) analog samples, which are skipped. Storage is
/// 32-bit float when POINT:SCALE < 0, else 16-bit integers scaled by POINT:SCALE; analog
/// samples use the same storage. A point whose residual word is negative is a gap.
///
/// Frame count: POINT:FRAMES (unsigned 16-bit, or float); when it is 65535 POINT:LONG_FRAMES
/// or TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD (two 16-bit words, low first) take over;
/// without POINT:FRAMES the header's last − first + 1. Times are (first_frame − 1 + i) / rate,
/// so frame 1 is at t = 0 as in TRC files.
///
/// Hostile input: every count and offset is checked against the file size before anything is
/// allocated or read; every error is a ParseError naming the file and the byte offset.
#include <io/error.hpp>
#include <io/marker_trial.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io {

/// Processor (number format) of a C3D file: parameter-section byte 4.
enum class C3dProcessor : uint8_t { intel = 84, dec = 85, mips = 86 };

/// Element type of a C3D parameter (its stored length byte).
enum class C3dType : int8_t { character = -1, byte = 1, int16 = 2, float32 = 4 };

/// One parameter of the parameter section, decoded.
struct C3dParameter {
  std::string group;             ///< group name, upper case
  std::string name;              ///< parameter name, upper case
  C3dType type = C3dType::byte;  ///< element type
  std::vector<int> dimensions;   ///< as stored (FORTRAN order: the first varies fastest); empty = scalar
  /// Numeric elements in storage order: bytes as 0..255, int16 signed, float32 as read.
  std::vector<double> numbers;
  /// Character data: one string per column of the first dimension, trailing blanks and NULs
  /// removed (a scalar or 1-D character parameter is one string).
  std::vector<std::string> strings;
  std::string description;
  bool locked = false;       ///< negative name length in the file
  uint64_t byte_offset = 0;  ///< where the record starts in the file
};

/// Options of read_c3d / parse_c3d.
struct C3dReadOptions {
  /// Keep the decoded parameter table in the result (the reader always decodes it).
  bool keep_parameters = true;
};

/// A C3D file read.
struct C3dReadResult {
  MarkerTrial trial;                  ///< points in metres (POINT:UNITS converted), gaps NaN/invalid
  std::vector<double> residuals_m;    ///< frames × markers, metres; NaN for gaps
  std::vector<uint8_t> camera_masks;  ///< frames × markers: the 7 camera bits of the residual word
  C3dProcessor processor = C3dProcessor::intel;
  bool float_storage = false;        ///< POINT:SCALE < 0
  double point_scale = 0.0;          ///< POINT:SCALE as stored
  std::string point_units;           ///< POINT:UNITS as stored ("mm" when absent)
  int analog_channels = 0;           ///< ANALOG:USED
  int analog_samples_per_frame = 0;  ///< ANALOG:RATE / POINT:RATE
  double analog_rate_hz = 0.0;       ///< ANALOG:RATE (0 without analog data)
  uint64_t data_start_byte = 0;      ///< first byte of the data section
  /// Every parameter, keyed "GROUP:NAME" in upper case (empty when keep_parameters is false).
  std::map<std::string, C3dParameter> parameters;
  /// Tolerated inconsistencies (header and parameters disagreeing, generated labels, ...).
  std::vector<std::string> warnings;

  /// The parameter GROUP:NAME (case-insensitive) or nullptr.
  const C3dParameter* parameter(std::string_view group, std::string_view name) const;
};

/// Reads the 3D points of a C3D file. Throws IoError when the file cannot be read and
/// ParseError (file, byte offset) when it is malformed: wrong key byte, unknown processor,
/// parameter records or offsets outside the parameter section, a data section that does not
/// fit in the file, a missing or non-positive rate, a zero or non-finite scale, unknown units,
/// an analog rate that is not a whole multiple of the point rate.
C3dReadResult read_c3d(const std::filesystem::path& path, const C3dReadOptions& options = {});

/// As read_c3d, on bytes already in memory; `source_name` names them in errors. Throws
/// ParseError only.
C3dReadResult parse_c3d(std::span<const uint8_t> bytes, const std::string& source_name,
                        const C3dReadOptions& options = {});

/// As parse_c3d on uint8_t bytes (the std::byte spelling the other readers take).
inline C3dReadResult parse_c3d(std::span<const std::byte> bytes, const std::string& source_name,
                               const C3dReadOptions& options = {}) {
  return parse_c3d(std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), source_name, options);
}

/// Human-readable one-line summary of a parameter ("POINT:RATE float32 [] = 200"), values
/// cut after `max_values`. For inspection tools and test messages.
std::string describe(const C3dParameter& parameter, size_t max_values = 8);

}  // namespace msk::io
