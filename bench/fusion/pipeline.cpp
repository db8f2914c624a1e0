/// \file The parent side of the fusion bus benchmark (pipeline.hpp): source and sink
/// participants, the node child, the paced and the as-fast-as-possible phases.
#include "pipeline.hpp"

#include "json_line.hpp"
#include "stats.hpp"

#include <bus/reader.hpp>
#include <bus/sample_info.hpp>
#include <fusion/source/motion_source.hpp>
#include <model_bus/model_bus.hpp>
#include <fusion_node/fusion_node.hpp>
#include <process/child_process.hpp>
#include <wire/types.hpp>

#include <unistd.h>

#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <thread>

namespace bench {
namespace {

using Clock = std::chrono::steady_clock;
using msk::process::ChildProcess;
using msk::process::ChildSpec;

/// What the sink saw of one phase.
struct PhaseResult {
  std::vector<double> latency_us;  ///< source stamp → region poses taken, per frame
  int64_t received = 0;
  double seconds = 0;               ///< first to last arrival
  double frames_per_s = 0;          ///< (received - 1) / seconds
  int64_t poses = 0, unsolved = 0;  ///< region poses received, and of those unsolved
  void count(const msk::wire::RegionPoses& p) {
    poses += static_cast<int64_t>(p.poses.size());
    for (const auto& q : p.poses) unsolved += q.quality == msk::wire::PoseQuality::POSE_UNSOLVED;
  }
};

/// Takes region poses until `expected` have arrived or none came for `idle`.
PhaseResult sink(bus::Reader<msk::wire::RegionPoses>& reader, int expected, std::chrono::milliseconds idle,
                 std::chrono::milliseconds first_wait) {
  PhaseResult r;
  r.latency_us.reserve(static_cast<size_t>(expected));
  Clock::time_point first{}, last{};
  auto wait = first_wait;
  while (r.received < expected) {
    auto s = reader.take(wait);
    if (!s) break;
    const int64_t now = bus::now_ns();
    last = Clock::now();
    if (r.received++ == 0) first = last;
    wait = idle;
    r.latency_us.push_back(static_cast<double>(now - s->data.header.source_stamp_ns) * 1e-3);
    r.count(s->data);
    while (r.received < expected && (s = reader.try_take())) {
      ++r.received;
      r.latency_us.push_back(static_cast<double>(bus::now_ns() - s->data.header.source_stamp_ns) * 1e-3);
      r.count(s->data);
      last = Clock::now();
    }
  }
  r.seconds = std::chrono::duration<double>(last - first).count();
  r.frames_per_s = r.seconds > 0 ? static_cast<double>(r.received - 1) / r.seconds : 0.0;
  return r;
}

std::string vendor_name(bus::Vendor v) { return std::string(bus::to_string(v)); }

}  // namespace

void run_pipeline_pair(const PipelineOptions& o, const FusionCase& c, bus::Vendor source_vendor,
                       bus::Vendor fusion_vendor) {
  const std::string part = "msk-bench-fusion-" + std::to_string(getpid()) + "-" + vendor_name(source_vendor) + "-" +
                           vendor_name(fusion_vendor);
  const Endpoint src_ep{source_vendor, o.domain, part, o.deploy_dir};
  const Endpoint fus_ep{fusion_vendor, o.domain, part, o.deploy_dir};

  // Sink side (the fusion vendor): the model publisher and the region-pose reader (keep-all).
  // As fast as possible and every frame: the lossless mode (a slow stage slows the source).
  bus::Participant sink_p(lossless(participant_options(fus_ep, "msk-bench-fusion-sink")));
  msk::model::ModelPublisher models(sink_p);
  bus::Reader<msk::wire::RegionPoses> poses(sink_p, msk::fusion::topics::regions,
                                            bus::keep_all(bus::qos_for(bus::QosProfile::stream)));
  // Source side: the motion source in fast mode (reliable keep-all markers writer).
  bus::Participant src_p(lossless(participant_options(src_ep, "msk-bench-fusion-source")));
  msk::fusion::source::MotionSource source(src_p, c.trial, {.subject = c.name, .fast = true});
  models.publish(c.model);  // transient-local: the node gets it whenever it joins

  std::vector<std::string> args{"node"};
  for (const auto& a : endpoint_args(fus_ep)) args.push_back(a);
  if (!c.mapping.empty()) args.insert(args.end(), {"--mapping", c.mapping});
  if (!c.ik_setup.empty()) args.insert(args.end(), {"--ik-setup", c.ik_setup});
  args.insert(args.end(), {"--solver", o.solver});
  for (const auto& [region, markers] : c.clusters) {
    std::string spec = region + "=";
    for (const auto& m : markers) spec += (spec.back() == '=' ? "" : ",") + m;
    args.insert(args.end(), {"--cluster", spec});
  }
  ChildProcess node(
      ChildSpec{.program = msk::process::self_executable(), .args = args, .out = msk::process::ChildStdout::capture});
  const auto t_match = Clock::now();
  const auto ready = node.wait_for_line("ready", o.match_timeout);
  if (!ready)
    throw std::runtime_error("the fusion node never became ready (model, marker set and both streams matched)");
  const std::string solver = ready->substr(std::min(ready->size(), ready->find("ready") + 6));
  if (!source.wait_for_subscribers(1, o.match_timeout) || !poses.wait_for_matched(1, o.match_timeout))
    throw std::runtime_error("source or sink did not match the fusion node");
  const double match_s = std::chrono::duration<double>(Clock::now() - t_match).count();
  const int64_t rows = c.trial.frame_count();

  // Phase 1: paced frames; latency without queueing.
  std::exception_ptr failed;
  auto guarded = [&failed](auto&& body) {
    return [&failed, body] {
      try {
        body();
      } catch (...) {
        failed = std::current_exception();
      }
    };
  };
  std::thread paced(guarded([&] {
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.latency_rate_hz));
    const auto start = Clock::now();
    for (int k = 0; k < o.latency_frames; ++k) {
      std::this_thread::sleep_until(start + k * period);
      source.send(k % rows, static_cast<uint64_t>(k));
    }
  }));
  const PhaseResult lat = sink(poses, o.latency_frames, o.idle_timeout, o.match_timeout);
  paced.join();
  if (failed) std::rethrow_exception(failed);
  // Phase 2: as fast as possible (the source's writes block while the pipeline lags).
  msk::fusion::source::StreamReport report;
  std::thread fast(
      guarded([&] { report = source.stream({.schedule = {.loop = true, .max_frames = o.throughput_frames}}); }));
  const PhaseResult tp = sink(poses, o.throughput_frames, o.idle_timeout, o.match_timeout);
  fast.join();
  if (failed) std::rethrow_exception(failed);

  node.terminate();
  std::string out;
  node.read_all(out, std::chrono::milliseconds(1000));
  unsigned long long c_in = 0, c_out = 0, c_drop = 0, c_bad = 0;
  if (const auto at = out.find("counters "); at != std::string::npos)
    std::sscanf(out.c_str() + at, "counters %llu %llu %llu %llu", &c_in, &c_out, &c_drop, &c_bad);

  auto line = [&](const char* metric) {
    JsonLine j;
    j.add("bench", "fusion").add("metric", metric).add("writer", bus::to_string(source_vendor));
    j.add("reader", bus::to_string(fusion_vendor)).add("case", c.name).add("solver", solver);
    return j;
  };
  for (const bool is_median : {true, false}) {
    JsonLine j = line("fusion_bus_latency_us");
    j.add("stat", is_median ? "median" : "p99");
    j.add("value", is_median ? median(lat.latency_us) : quantile(lat.latency_us, 0.99)).add("unit", "us");
    j.add("rate_hz", o.latency_rate_hz).add("received", lat.received).add("sent", o.latency_frames);
    j.add("note",
          "source stamp (system clock at send) to RegionPoses taken at the sink; paced, no queueing; "
          "3 processes' worth of hops: source -> fusion node (child process) -> sink");
    j.emit();
  }
  JsonLine j = line("fusion_bus_frames_per_s");
  j.add("value", tp.frames_per_s).add("unit", "frames/s").add("received", tp.received).add("sent", o.throughput_frames);
  j.add("lost", static_cast<int64_t>(o.throughput_frames) - tp.received).add("seconds", tp.seconds);
  j.add("region_poses", tp.poses).add("region_poses_unsolved", tp.unsolved);
  j.add("source_frames_per_s", report.elapsed_s > 0 ? static_cast<double>(report.frames_sent) / report.elapsed_s : 0.0);
  j.add("latency_median_us", median(tp.latency_us)).add("latency_p99_us", quantile(tp.latency_us, 0.99));
  j.add("node_frames_in", static_cast<uint64_t>(c_in)).add("node_frames_out", static_cast<uint64_t>(c_out));
  j.add("node_bad_samples", static_cast<uint64_t>(c_bad)).add("match_s", match_s);  // node counters: both phases
  j.add("target", 5000.0).add("meets_target", tp.frames_per_s >= 5000.0);
  j.add("peer", "rtosim").add("peer_value", 2000.0).add("ratio", tp.frames_per_s / 2000.0);
  j.add("note",
        "as fast as possible, markers reliable keep-all; latency fields include queueing. peer_value is "
        "rtosim's published IK rate (2,000 frames/s), not measured in this run");
  j.emit();
}

}  // namespace bench
