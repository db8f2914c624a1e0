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

/// The instance ("subject", "subject/muscle"), frame index and source stamp of one
/// per-frame sample.
struct SampleFrame {
  std::string instance;
  uint64_t frame_index = 0;
  std::optional<int64_t> source_stamp_ns;  ///< acquisition time (ns since the Unix epoch); none if cut off
};

/// The instance, frame and source stamp of `cdr`, a serialized sample (encapsulation header
/// first) of type `type_name`; none for a type that is not a frame stream of the wire
/// contract, or bytes that end before the frame index (never reads past `cdr`).
std::optional<SampleFrame> sample_frame(const std::string& type_name, std::span<const std::byte> cdr);

/// Latency from the source stamp to the recorder's receipt (the message's log time) over the
/// samples of one instance, in seconds; both clocks are the hosts' wall clocks, so across
/// hosts it is only as good as their synchronisation.
struct FrameLatency {
  uint64_t samples = 0;  ///< samples with a source stamp
  double median_s = 0, p99_s = 0, max_s = 0;
};

/// The frames of one topic's instance in a recording.
struct FrameCoverage {
  uint64_t samples = 0;                                ///< samples (a frame delivered twice counts twice)
  uint64_t first = 0, last = 0;                        ///< lowest and highest frame index
  std::vector<std::pair<uint64_t, uint64_t>> missing;  ///< inclusive ranges between first and last
  FrameLatency latency;
  uint64_t missing_count() const;
  uint64_t distinct() const { return last - first + 1 - missing_count(); }
};

/// Median, 99th percentile (nearest rank) and maximum of `latencies_s` (reordered); zeros
/// when it is empty.
FrameLatency summarise_latency(std::vector<double>& latencies_s);

/// Per (topic, instance): the frames the recording `files` holds (frame stream topics only).
/// \throws what read_recording throws.
std::map<std::pair<std::string, std::string>, FrameCoverage> frame_coverage(
    const std::vector<std::filesystem::path>& files);

}  // namespace msk::recorder
