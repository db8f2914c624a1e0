#pragma once
/// \file Private: the C3D header record and the data layout resolved from the header and
/// the parameters (counts, rates, scale, units, analog interleave, frame count, labels).
#include "c3d_bytes.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace msk::io::c3d_detail {

/// The 12-word header record.
struct Header {
  uint16_t points = 0;
  uint16_t analog_total = 0;  // analog channels × samples per frame (16-bit)
  uint16_t first_frame = 0;
  uint16_t last_frame = 0;
  double scale = 0.0;
  uint16_t data_start = 0;
  uint16_t analog_per_frame = 0;
  double rate = 0.0;
};

/// Layout and conventions resolved from the header and the parameters.
struct Layout {
  uint64_t points = 0;
  uint64_t frames = 0;
  int64_t first_frame = 1;
  double scale = 0.0;
  double rate = 0.0;
  uint64_t data_start_block = 0;
  uint64_t analog_channels = 0;
  uint64_t analog_per_frame = 0;
  double analog_rate = 0.0;
  double units_per_metre = 1000.0;
  std::string units = "mm";
};

/// The parameters and warnings a layout is resolved from, with typed look-ups.
struct Context {
  const Bytes& b;
  const std::map<std::string, C3dParameter>& params;
  std::vector<std::string>& warnings;

  const C3dParameter* get(const char* key) const {
    const auto it = params.find(key);
    return it == params.end() ? nullptr : &it->second;
  }
  void warn(uint64_t at, const std::string& what) const { warnings.push_back(warning_at(b, at, what)); }
  /// First numeric value of a parameter, or nullopt when absent or empty.
  std::optional<double> number(const char* key) const {
    const C3dParameter* p = get(key);
    if (p == nullptr || p->numbers.empty()) return std::nullopt;
    return p->numbers[0];
  }
  /// A count stored as an unsigned 16-bit word (int16 read as unsigned) or as a float.
  std::optional<uint64_t> count(const char* key, size_t index = 0) const {
    const C3dParameter* p = get(key);
    if (p == nullptr || p->numbers.size() <= index) return std::nullopt;
    const double v = p->numbers[index];
    if (p->type == C3dType::int16) return static_cast<uint64_t>(v < 0 ? v + 65536.0 : v);
    if (!std::isfinite(v) || v < 0.0 || v != std::floor(v) || v > 4294967295.0)
      b.fail(p->byte_offset, std::string(key) + " is not a count: " + std::to_string(v));
    return static_cast<uint64_t>(v);
  }
};

/// Reads the 12-word header record (after the processor is known).
Header read_header(const Bytes& b);
/// Resolves the layout: parameters first, the header as fallback, disagreements as warnings.
/// Throws ParseError on a zero/non-finite scale, a non-positive rate (with frames), units that
/// are not a length, or an analog rate that is not a whole multiple of the point rate.
Layout resolve_layout(const Context& c, const Header& h);
/// POINT:LABELS, LABELS2, ... for `points` points; missing or empty labels become unlabelled_<n>.
std::vector<std::string> resolve_labels(const Context& c, uint64_t points);

}  // namespace msk::io::c3d_detail
