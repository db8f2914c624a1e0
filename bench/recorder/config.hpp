#pragma once
/// \file What one run of msk-bench-recorder measures, and where: the options every part reads.
#include "common.hpp"
#include "json_line.hpp"

#include <bus/participant.hpp>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace bench {

/// The options of a run, from the command line (--quick shrinks the counts).
struct RecorderBenchConfig {
  std::filesystem::path dir;      ///< the run's scratch directory: every file written goes here
  uint64_t disk_mb = 512;         ///< MiB written by the sequential-write probe
  int disk_repeats = 3;           ///< probes; the fastest is the peer (a VM's disk varies run to run)
  uint64_t mesh_count = 1000;     ///< mesh samples per throughput case
  uint64_t frame_count = 200000;  ///< marker frames per throughput case
  uint64_t replay_count = 2000;   ///< marker frames in the replayed recording
  size_t mesh_vertices = 45000;   ///< 3 floats each: ~540 KB of CDR
  size_t frame_markers = 75;      ///< 3 floats and a flag each: ~1 KB of CDR
  double replay_rate_hz = 200;    ///< recorded rate of the replayed frames
  std::vector<std::string> only;  ///< the recording cases to run (e.g. "bus_frame_zstd"); empty: all
  Endpoint writer;                ///< the publishing side (writer, player)
  Endpoint recorder;              ///< the recording side (recorder, replay reader)
};

/// A line of this bench: {"bench":"recorder","metric":metric}, to which the caller adds the rest.
inline JsonLine recorder_line(const std::string& metric) {
  JsonLine j;
  j.add("bench", "recorder").add("metric", metric);
  return j;
}

/// The two participants of a run: the publishing side and the recording side, in this process.
struct Rig {
  bus::Participant source;
  bus::Participant sink;
  explicit Rig(const RecorderBenchConfig& c)
      : source(participant_options(c.writer, "msk-bench-recorder-source")),
        sink(participant_options(c.recorder, "msk-bench-recorder-sink")) {}
};

}  // namespace bench
