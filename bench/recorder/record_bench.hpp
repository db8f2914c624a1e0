#pragma once
/// \file Recording throughput: samples written to MCAP through the BagWriter alone (the disk
/// path) and through the bus (a writer in one participant, the Recorder in another), for
/// ~540 KB meshes and ~1 KB marker frames, uncompressed and zstd, every figure synced to disk.
#include "config.hpp"
#include "payloads.hpp"

#include <recorder_node/recorder_node.hpp>
#include <recorder/bag_writer.hpp>

#include <mcap/records.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace bench {

/// What one recording did. Times run from the first write to the files being closed
/// (`unsynced_seconds`) and then fdatasync'ed (`seconds`).
struct RecordFigures {
  uint64_t messages = 0;
  uint64_t payload_bytes = 0;  ///< CDR bytes of the samples recorded (encapsulation header included)
  uint64_t file_bytes = 0;     ///< the MCAP files' size
  double unsynced_seconds = 0;
  double seconds = 0;
  double write_seconds = 0;  ///< through the bus: the writer's loop alone (the rest is the recorder catching up)
  std::optional<msk::recorder::RecorderCounters> counters;  ///< through the bus only
  uint64_t queue_peak_bytes = 0;                            ///< through the bus: the recorder's queue at its fullest
};

/// One kind of sample as recorded: its CDR (cycled through when writing) and its typed form.
template <class T>
struct Workload {
  std::string kind;        ///< "mesh" or "frame"
  std::vector<T> samples;  ///< distinct samples; sample i of a run is samples[i % size] with frame index i
  std::vector<Bytes> cdr;  ///< their CDR, as the bus carries it
  uint64_t count = 0;      ///< samples per run
  size_t sample_bytes() const { return cdr.empty() ? 0 : cdr.front().size(); }
};

/// "none" or "zstd" (what the metric names say).
inline const char* compression_label(mcap::Compression c) {
  return c == mcap::Compression::none ? "none" : c == mcap::Compression::zstd ? "zstd" : "lz4";
}

/// The bag options of a case: one file in `dir`, named after the case.
msk::recorder::BagOptions bag_options(const RecorderBenchConfig& c, const std::string& name, mcap::Compression z);

/// The stream every BagWriter case records: `topic` of `type_name`, reliable keep-all.
msk::recorder::StreamInfo bench_stream(const std::string& topic, const std::string& type_name);

/// Records `count` samples cycled from `cdr` with a BagWriter, then closes and syncs the file.
RecordFigures record_with_bag_writer(const std::vector<Bytes>& cdr, uint64_t count,
                                     const msk::recorder::StreamInfo& stream, const msk::recorder::BagOptions& o);

/// Records the workload through the bus: a reliable keep-all writer in rig.source, the
/// Recorder in rig.sink; waits for every sample to be written, stops and syncs.
/// \throws std::runtime_error when matching fails or the recorder stalls.
template <class T>
RecordFigures record_through_bus(Rig& rig, const Workload<T>& w, const std::string& topic,
                                 const msk::recorder::BagOptions& o);

/// Prints the line of one case. `disk_mb_per_s` is the peer of the uncompressed cases.
void emit_record_line(const RecorderBenchConfig& c, const std::string& path, const std::string& kind,
                      mcap::Compression z, size_t sample_bytes, const RecordFigures& f, double disk_mb_per_s);

/// Every case: BagWriter then bus, mesh then frame, none then zstd. A failed case is logged
/// and clears `ok`; the others still run.
void run_record_bench(const RecorderBenchConfig& c, Rig& rig, double disk_mb_per_s, bool& ok);

}  // namespace bench
