// Recording throughput through the BagWriter alone, the lines of every case and their order.
#include "record_bench.hpp"

#include "disk.hpp"

#include <bus/sample_info.hpp>

#include <algorithm>
#include <chrono>
#include <exception>

namespace bench {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// `distinct` samples made by `make(k)`, their CDR from the bus, and the run's count.
template <class T, class Make>
Workload<T> make_workload(Rig& rig, const std::string& kind, size_t distinct, uint64_t count, Make&& make) {
  Workload<T> w{.kind = kind, .count = count};
  for (size_t k = 0; k < distinct; ++k) w.samples.push_back(make(k));
  w.cdr = serialize_via_bus(rig.source, rig.sink, "bench/recorder/serialize/" + kind, w.samples);
  log("%s: %zu distinct samples of %zu bytes of CDR", kind.c_str(), distinct, w.sample_bytes());
  return w;
}

/// Runs `part`; an exception is logged and clears `ok`.
template <class F>
void guarded(const std::string& what, bool& ok, F&& part) {
  try {
    part();
  } catch (const std::exception& e) {
    log("%s failed: %s", what.c_str(), e.what());
    ok = false;
  }
}

/// Whether the case `name` runs (--only).
bool selected(const RecorderBenchConfig& c, const std::string& name) {
  return c.only.empty() || std::find(c.only.begin(), c.only.end(), name) != c.only.end();
}

/// Whether any case of workload `kind` runs.
bool any_selected(const RecorderBenchConfig& c, const std::string& kind) {
  for (const char* path : {"bag_", "bus_"})
    for (const char* z : {"_none", "_zstd"})
      if (selected(c, path + kind + z)) return true;
  return false;
}

/// The BagWriter and bus cases of one workload, none then zstd.
template <class T>
void run_workload(const RecorderBenchConfig& c, Rig& rig, const Workload<T>& w, double disk, bool& ok) {
  const std::string type = bus::type_support<T>().type_name;
  for (const auto z : {mcap::Compression::none, mcap::Compression::zstd}) {
    const std::string name = std::string("bag_") + w.kind + "_" + compression_label(z);
    if (!selected(c, name)) continue;
    guarded(name, ok, [&] {
      const auto f =
          record_with_bag_writer(w.cdr, w.count, bench_stream("bench/recorder/" + name, type), bag_options(c, name, z));
      emit_record_line(c, "bag", w.kind, z, w.sample_bytes(), f, disk);
    });
  }
  for (const auto z : {mcap::Compression::none, mcap::Compression::zstd}) {
    const std::string name = std::string("bus_") + w.kind + "_" + compression_label(z);
    if (!selected(c, name)) continue;
    guarded(name, ok, [&] {
      const auto f = record_through_bus(rig, w, "bench/recorder/" + name, bag_options(c, name, z));
      emit_record_line(c, "bus", w.kind, z, w.sample_bytes(), f, disk);
    });
  }
}

}  // namespace

msk::recorder::BagOptions bag_options(const RecorderBenchConfig& c, const std::string& name, mcap::Compression z) {
  return {.path = c.dir / (name + ".mcap"), .compression = z, .compression_level = 1};
}

msk::recorder::StreamInfo bench_stream(const std::string& topic, const std::string& type_name) {
  return {.topic = topic, .type_name = type_name, .writer = {}, .qos = bench_qos(), .dds_sequence = false};
}

RecordFigures record_with_bag_writer(const std::vector<Bytes>& cdr, uint64_t count,
                                     const msk::recorder::StreamInfo& stream, const msk::recorder::BagOptions& o) {
  std::vector<msk::recorder::RecordedSample> samples;
  for (const Bytes& b : cdr) samples.push_back({.cdr = b});
  RecordFigures f;
  const auto start = Clock::now();
  msk::recorder::BagWriter bag(o);
  const uint32_t id = bag.add_stream(stream);
  for (uint64_t i = 0; i < count; ++i) {
    auto& s = samples[i % samples.size()];
    s.stream = id;
    s.receive_ns = s.source_ns = bus::now_ns();
    s.sequence = static_cast<uint32_t>(i + 1);
    bag.write(s);
    f.payload_bytes += s.cdr.size();
  }
  bag.close();
  f.unsynced_seconds = since(start);
  sync_files(bag.files());
  f.seconds = since(start);
  f.messages = bag.messages();
  f.file_bytes = total_size(bag.files());
  remove_files(bag.files());
  return f;
}

void emit_record_line(const RecorderBenchConfig& c, const std::string& path, const std::string& kind,
                      mcap::Compression z, size_t sample_bytes, const RecordFigures& f, double disk_mb_per_s) {
  const double mb = static_cast<double>(f.payload_bytes) / 1e6;
  const double value = f.seconds > 0 ? mb / f.seconds : 0.0;
  JsonLine j = recorder_line("record_" + path + "_" + kind + "_" + compression_label(z) + "_MBps");
  j.add("value", value).add("unit", "MB/s").add("synced", true);
  j.add("messages_per_s", f.seconds > 0 ? static_cast<double>(f.messages) / f.seconds : 0.0);
  j.add("messages", f.messages).add("sample_bytes", static_cast<uint64_t>(sample_bytes));
  j.add("payload_bytes", f.payload_bytes).add("file_bytes", f.file_bytes).add("seconds", f.seconds);
  j.add("unsynced_MBps", f.unsynced_seconds > 0 ? mb / f.unsynced_seconds : 0.0);
  j.add("compression", compression_label(z));
  if (z == mcap::Compression::none) {
    // Without a disk probe (--no-disk) the peer figures are null.
    const auto peer = disk_mb_per_s > 0 ? std::optional<double>(disk_mb_per_s) : std::nullopt;
    const auto ratio = peer ? std::optional<double>(value / *peer) : std::nullopt;
    j.add("peer", "disk_seq_write").add("peer_value", peer).add("ratio", ratio);
    j.add("target_ratio", 0.8).add("meets_target", ratio.has_value() && *ratio >= 0.8);
  } else {
    j.add("compression_level", 1);
    j.add("compression_ratio", f.file_bytes > 0 ? static_cast<double>(f.payload_bytes) / f.file_bytes : 0.0);
  }
  if (f.counters) {
    j.add("writer", bus::to_string(c.writer.vendor)).add("reader", bus::to_string(c.recorder.vendor));
    j.add("received", f.counters->received).add("written", f.counters->written);
    j.add("dropped", f.counters->dropped).add("queue_peak_bytes", f.queue_peak_bytes);
    j.add("write_seconds", f.write_seconds);
    j.add("note",
          "bus::Writer (reliable keep-all) -> Recorder in another participant of this process; first "
          "write to Recorder::stop (file closed) plus fdatasync; payload = CDR with its 4-byte header");
  } else {
    j.add("note",
          "BagWriter::write of pre-serialized samples; construction to close plus fdatasync; payload = "
          "CDR with its 4-byte header");
  }
  j.emit();
}

void run_record_bench(const RecorderBenchConfig& c, Rig& rig, double disk_mb_per_s, bool& ok) {
  guarded("mesh cases", ok, [&] {
    if (!any_selected(c, "mesh")) return;
    // 4 x 540 KB: a sample's repeat lies beyond zstd level 1's window.
    const auto w = make_workload<msk::wire::DeformedMesh>(rig, "mesh", 4, c.mesh_count,
                                                          [&](size_t k) { return mesh_sample(k, c.mesh_vertices); });
    run_workload(c, rig, w, disk_mb_per_s, ok);
  });
  guarded("frame cases", ok, [&] {
    if (!any_selected(c, "frame")) return;
    // 4 MB of distinct frames: more than zstd level 1's window (512 KB), so cycling through
    // them does not compress as repeats would.
    const auto distinct = static_cast<size_t>(std::min<uint64_t>(c.frame_count, 4096));
    const auto w = make_workload<msk::wire::MarkerFrame>(rig, "frame", distinct, c.frame_count,
                                                         [&](size_t k) { return marker_frame(k, c.frame_markers); });
    run_workload(c, rig, w, disk_mb_per_s, ok);
  });
}

}  // namespace bench
