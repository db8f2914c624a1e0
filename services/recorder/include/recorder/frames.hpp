#pragma once
/// \file Which frame indices a recording holds, per topic and instance: read from each
/// per-frame sample's own header (the wire contract's frame stream types open with their key
/// strings and a FrameHeader), so a recording shows exactly which frames a stage lost.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace msk::recorder {

/// The instance ("subject", "subject/muscle") and frame index of one per-frame sample.
struct SampleFrame {
  std::string instance;
  uint64_t frame_index = 0;
};

/// The instance and frame of `cdr`, a serialized sample (encapsulation header first) of type
/// `type_name`; none for a type that is not a frame stream of the wire contract, or bytes
/// that end before the frame index (never reads past `cdr`).
std::optional<SampleFrame> sample_frame(const std::string& type_name, std::span<const std::byte> cdr);

/// The frames of one topic's instance in a recording.
struct FrameCoverage {
  uint64_t samples = 0;                                ///< samples (a frame delivered twice counts twice)
  uint64_t first = 0, last = 0;                        ///< lowest and highest frame index
  std::vector<std::pair<uint64_t, uint64_t>> missing;  ///< inclusive ranges between first and last
  uint64_t missing_count() const;
  uint64_t distinct() const { return last - first + 1 - missing_count(); }
};

/// Per (topic, instance): the frames the recording `files` holds (frame stream topics only).
/// \throws what read_recording throws.
std::map<std::pair<std::string, std::string>, FrameCoverage> frame_coverage(
    const std::vector<std::filesystem::path>& files);

}  // namespace msk::recorder
