// The wrapping service on the bus (service.hpp): a client participant publishes the patient
// model and the sweep's region poses; a WrappingNode on a participant of its own, spun on this
// thread as msk-wrapping's main spins it, deforms them on its worker threads. Frames go out
// saturating the service (a new one whenever a muscle finishes one), then paced at 60 Hz.
#include "service.hpp"

#include "common.hpp"
#include "json_line.hpp"
#include "stats.hpp"

#include <bus/sample_info.hpp>
#include <bus/writer.hpp>
#include <model_bus/model_bus.hpp>
#include <wrapping_node/wrapping_node.hpp>

#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#ifndef MSK_BENCH_SOURCE_DIR
#define MSK_BENCH_SOURCE_DIR "."
#endif

namespace bench {
namespace {

using Clock = std::chrono::steady_clock;
using msk::wrapping::WrappingCounters;
constexpr std::chrono::seconds kWait{60};  ///< discovery, the model, a take, the workers going idle
constexpr double kPacedHz = 60;

/// One finished muscle frame, as the node's observer saw it.
struct Done {
  std::string muscle;
  uint64_t frame = 0;
  double latency_ms = 0, solve_ms = 0;  ///< send stamp → finished; the deformer's own time
  Clock::time_point at;
  bool ok = false;
};

/// Every finished muscle frame (the node's workers call add concurrently).
class Results {
 public:
  void add(const msk::wrapping::MuscleResult& r) {
    Done d{.muscle = r.muscle,
           .frame = r.frame_index,
           .latency_ms = 1e-6 * double(bus::now_ns() - r.source_stamp_ns),
           .solve_ms = r.frame ? 1e3 * r.frame->solve_time_s : 0.0,
           .at = Clock::now(),
           .ok = r.frame.has_value()};
    {
      std::lock_guard lock(mutex_);
      done_.push_back(std::move(d));
    }
    grew_.notify_all();
  }
  /// Waits up to `timeout` for more than `n` results.
  bool wait_beyond(size_t n, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    return grew_.wait_for(lock, timeout, [&] { return done_.size() > n; });
  }
  size_t count() const {
    std::lock_guard lock(mutex_);
    return done_.size();
  }
  /// The results of frames first … last.
  std::vector<Done> between(uint64_t first, uint64_t last) const {
    std::lock_guard lock(mutex_);
    std::vector<Done> out;
    for (const auto& d : done_)
      if (d.frame >= first && d.frame <= last) out.push_back(d);
    return out;
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable grew_;
  std::vector<Done> done_;
};

bus::ParticipantOptions loopback(bus::Vendor vendor, const ServiceBenchOptions& o, const char* name) {
  const std::string partition =
      "msk-bench-wrapping-" + std::to_string(getpid()) + "-" + o.vendor + (o.impenetrable ? "-impenetrable" : "");
  const Endpoint e{vendor, static_cast<uint32_t>(o.domain), partition, MSK_BENCH_SOURCE_DIR "/deploy"};
  return participant_options(e, name);
}

/// The client's and the node's participants and endpoints. The node is declared last: it goes
/// first, joining its workers before the results they report into.
struct Rig {
  bus::Participant client_p, node_p;
  msk::model::ModelPublisher models;
  bus::Writer<msk::wire::RegionPoses> poses;
  Results results;
  msk::wrapping::WrappingNode node;

  Rig(const Sweep& s, const ServiceBenchOptions& o, bus::Vendor v)
      : client_p(loopback(v, o, "msk-bench-wrapping-client")),
        node_p(loopback(v, o, "msk-bench-wrapping-node")),
        models(client_p),
        poses(client_p, msk::wrapping::topics::regions, bus::QosProfile::stream, 64),
        node(node_p, node_options(s, o)) {
    node.on_mesh([this](const msk::wrapping::MuscleResult& r) { results.add(r); });
  }
  static msk::wrapping::WrappingNodeOptions node_options(const Sweep& s, const ServiceBenchOptions& o) {
    msk::wrapping::WrappingNodeOptions n{.model_subject = s.model.subject};
    n.deformation.bone_impenetrability = o.impenetrable;
    return n;
  }
};

/// Spins the node until `done()` holds. \throws std::runtime_error naming `what` after kWait.
template <class Cond>
void spin_until(Rig& r, Cond&& done, const std::string& what) {
  const auto deadline = Clock::now() + kWait;
  while (!done())
    if (Clock::now() > deadline)
      throw std::runtime_error("wrapping service bench: " + what + "; node: " + r.node.last_error());
}

/// Sends sweep frame `index` (cycling), stamped now, and spins the node until it has taken it.
void send(Rig& r, const Sweep& s, uint64_t index) {
  const auto& f = s.frames[index % s.frames.size()];
  const auto& m = s.model;
  msk::wire::RegionPoses out{.subject = m.subject, .header = {.frame_index = index, .model_revision = m.revision}};
  for (size_t i = 0; i < m.regions.size(); ++i) {
    const auto& p = f.region_motions[i];
    out.poses.push_back({.region = m.regions[i].name,
                         .transform = {.q = {p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()},
                                       .t = {p.translation.x(), p.translation.y(), p.translation.z()}}});
  }
  out.header.source_stamp_ns = bus::now_ns();
  r.poses.write(out, out.header.source_stamp_ns);
  spin_until(
      r, [&] { return r.node.spin_once(std::chrono::milliseconds(5)) > 0; },
      "the node did not take region-pose frame " + std::to_string(index));
}

/// What one phase sent and what the node did with it.
struct Phase {
  uint64_t first = 0, last = 0;  ///< frame numbers sent
  double send_s = 0;             ///< first send → last frame taken
  WrappingCounters before, after;
  std::vector<Done> done;
  int64_t frames() const { return static_cast<int64_t>(last - first + 1); }
};

/// Waits until a muscle has finished a frame beyond the first `seen` (or every worker is idle).
void wait_for_mesh(Rig& r, size_t seen, uint64_t index) {
  spin_until(
      r, [&] { return r.results.wait_beyond(seen, std::chrono::milliseconds(1)) || r.node.wait_idle({}); },
      "no muscle finished a frame after region-pose frame " + std::to_string(index));
}

/// How a phase feeds the node, frame after frame once it has taken the one before: at once
/// (the lines' capacity); once a muscle has finished a frame since (the workers always find a
/// newer frame waiting: the deformation runs saturated); or at 60 Hz.
enum class Feed { burst, saturate, paced };

/// Sends frames first … first+count-1, then waits for the workers to finish or drop them.
Phase run_phase(Rig& r, const Sweep& s, uint64_t first, int count, Feed feed) {
  Phase p{.first = first, .last = first + static_cast<uint64_t>(count) - 1, .before = r.node.counters()};
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1 / kPacedHz));
  const auto start = Clock::now();
  for (int k = 0; k < count; ++k) {
    const auto index = first + static_cast<uint64_t>(k);
    const size_t seen = r.results.count();
    if (feed == Feed::paced) std::this_thread::sleep_until(start + k * period);
    send(r, s, index);
    if (feed == Feed::saturate && k + 1 < count) wait_for_mesh(r, seen, index);
  }
  p.send_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (!r.node.wait_idle(kWait)) throw std::runtime_error("wrapping service bench: the muscle workers never went idle");
  r.node.spin_once(std::chrono::milliseconds(0));  // status with the final counters
  p.after = r.node.counters();
  p.done = r.results.between(p.first, p.last);
  return p;
}

/// One muscle's share of a phase.
struct MuscleStats {
  int64_t meshes = 0, errors = 0;
  Clock::time_point first{}, last{};
  std::vector<double> latency_ms, solve_ms;
  /// Sustained rate: intervals between the first and last finished mesh over that time.
  double rate_hz() const {
    const double span = std::chrono::duration<double>(last - first).count();
    return meshes > 1 && span > 0 ? double(meshes - 1) / span : 0.0;
  }
};

std::map<std::string, MuscleStats> by_muscle(const Sweep& s, const Phase& p) {
  std::map<std::string, MuscleStats> out;
  for (const auto& m : s.model.muscles) out[m.name];
  for (const auto& d : p.done) {
    auto& m = out[d.muscle];
    if (!d.ok) {
      ++m.errors;
      continue;
    }
    m.first = m.meshes++ == 0 ? d.at : std::min(m.first, d.at);
    m.last = std::max(m.last, d.at);
    m.latency_ms.push_back(d.latency_ms), m.solve_ms.push_back(d.solve_ms);
  }
  for (const auto& [name, m] : out)
    if (m.meshes == 0) throw std::runtime_error("wrapping service bench: no deformed mesh of " + name);
  return out;
}

int parallel_muscles() { return std::max(1, static_cast<int>(std::thread::hardware_concurrency()) - 1); }

JsonLine line(const Sweep& s, const ServiceBenchOptions& o, const char* metric) {
  JsonLine j;
  j.add("bench", "wrapping").add("metric", metric).add("vendor", o.vendor).add("impenetrable", o.impenetrable);
  j.add("input", s.input);
  return j;
}

void emit_sustained(const Sweep& s, const ServiceBenchOptions& o, const Phase& p) {
  const auto stats = by_muscle(s, p);
  const auto dropped = p.after.meshes_dropped - p.before.meshes_dropped;
  auto slowest = stats.begin();
  for (auto it = stats.begin(); it != stats.end(); ++it)
    if (it->second.rate_hz() < slowest->second.rate_hz()) slowest = it;
  JsonLine top = line(s, o, "service_mesh_frames_per_s");
  top.add("value", slowest->second.rate_hz()).add("unit", "Hz").add("target_hz", 60.0);
  top.add("meets_target", slowest->second.rate_hz() >= 60.0).add("slowest_muscle", slowest->first);
  top.add("frames_sent", p.frames()).add("dropped", dropped).add("send_s", p.send_s);
  for (const auto& [name, m] : stats) top.add("meshes_" + name, m.meshes);
  top.add("muscle_errors", p.after.muscle_errors - p.before.muscle_errors).add("parallel_muscles", parallel_muscles());
  top.add("note",
          "saturated: each frame sent once a muscle finished one since the last send; rate = (meshes - 1) / "
          "(first to last finished mesh) of the slowest muscle, seen by WrappingNode::on_mesh before the "
          "mesh is written");
  top.emit();
  for (const auto& [name, m] : stats) {
    JsonLine j = line(s, o, "service_muscle_frames_per_s");
    j.add("muscle", name).add("value", m.rate_hz()).add("unit", "Hz").add("meshes", m.meshes);
    j.add("dropped", p.frames() - m.meshes - m.errors).add("errors", m.errors);
    j.add("seconds", std::chrono::duration<double>(m.last - m.first).count());
    j.add("solve_median_ms", median(m.solve_ms)).add("solve_p99_ms", quantile(m.solve_ms, 0.99));
    j.emit();
  }
}

/// The lines' rate when frames come as fast as the node takes them.
void emit_lines(const Sweep& s, const ServiceBenchOptions& o, const Phase& p) {
  const auto sets = p.after.line_sets_out - p.before.line_sets_out;
  JsonLine j = line(s, o, "service_line_sets_per_s");
  j.add("value", p.send_s > 0 ? double(sets) / p.send_s : 0.0).add("unit", "Hz").add("line_sets", sets);
  j.add("frames_per_s", p.send_s > 0 ? double(p.frames()) / p.send_s : 0.0).add("frames_sent", p.frames());
  j.add("dropped", p.after.meshes_dropped - p.before.meshes_dropped);
  j.add("note",
        "muscle/lines samples (one per muscle per frame), each frame sent once the node took the one "
        "before, over first send to last frame taken; the muscle workers run meanwhile");
  j.emit();
}

void emit_paced(const Sweep& s, const ServiceBenchOptions& o, const Phase& p) {
  const auto stats = by_muscle(s, p);
  JsonLine d = line(s, o, "service_paced_60hz_dropped");
  d.add("value", p.after.meshes_dropped - p.before.meshes_dropped).add("unit", "frames").add("rate_hz", kPacedHz);
  d.add("frames_sent", p.frames()).add("muscles", static_cast<int64_t>(stats.size()));
  for (const auto& [name, m] : stats) d.add("dropped_" + name, p.frames() - m.meshes - m.errors);
  d.emit();
  std::vector<double> all;
  for (const auto& [name, m] : stats) all.insert(all.end(), m.latency_ms.begin(), m.latency_ms.end());
  JsonLine l = line(s, o, "service_mesh_latency_ms");
  l.add("value", median(all)).add("unit", "ms").add("stat", "median").add("median_ms", median(all));
  l.add("p99_ms", quantile(all, 0.99)).add("meshes", static_cast<int64_t>(all.size())).add("rate_hz", kPacedHz);
  for (const auto& [name, m] : stats) l.add("median_ms_" + name, median(m.latency_ms));
  l.add("note", "region-pose send stamp to the muscle's deformed frame finished, all muscles; paced at 60 Hz");
  l.emit();
}

}  // namespace

void run_service_bench(const Sweep& sweep, const ServiceBenchOptions& options) {
  if (sweep.frames.empty() || options.frames < 2) throw std::invalid_argument("wrapping service bench: too few frames");
  Rig r(sweep, options, bus::parse_vendor(options.vendor));
  if (!r.models.wait_for_subscribers(1, kWait) || !r.poses.wait_for_matched(1, kWait) ||
      !r.node.wait_for_sources(1, kWait))
    throw std::runtime_error("wrapping service bench: the client and the node did not match on " + options.vendor);
  r.models.publish(sweep.model);
  spin_until(
      r, [&] { return r.node.spin_once(std::chrono::milliseconds(5)), r.node.has_model(); },
      "the node never assembled the model");
  // Frame 0 warms up: the workers factorise their deformers before their first frame.
  const Phase warm = run_phase(r, sweep, 0, 1, Feed::burst);
  const Phase saturated = run_phase(r, sweep, warm.last + 1, options.frames, Feed::saturate);
  emit_sustained(sweep, options, saturated);
  const Phase burst = run_phase(r, sweep, saturated.last + 1, options.frames, Feed::burst);
  emit_lines(sweep, options, burst);
  emit_paced(sweep, options, run_phase(r, sweep, burst.last + 1, std::min(options.frames, 240), Feed::paced));
}

}  // namespace bench
