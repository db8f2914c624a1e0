// Per-frame cost of the embedded and kinematic fibre updates over a sweep.
#include "per_frame_bench.hpp"

#include "json_line.hpp"
#include "stats.hpp"
#include "stopwatch.hpp"

#include <fibres/decomposition.hpp>
#include <fibres/kinematic.hpp>
#include <wrapping/deformation.hpp>

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace bench {
namespace {

using msk::fibres::FibreFrame;
using msk::fibres::FibreSet;
using msk::geometry::VertexMatrix;

/// One muscle's fibres, its bones and its deformed surface at every sweep frame.
struct MuscleCase {
  std::string name;
  FibreSet set;
  size_t origin = 0, insertion = 0;    ///< region indices
  std::vector<VertexMatrix> deformed;  ///< per sweep frame
};

/// Muscle m of the sweep decomposed at o's N × M, with its surface deformed at every frame.
MuscleCase prepare(const Sweep& s, size_t m, const PerFrameOptions& o) {
  const auto& muscle = s.model.muscles[m];
  const auto& mesh = s.model.find_mesh(muscle.mesh_part)->mesh;
  MuscleCase c{.name = muscle.name,
               .set = msk::fibres::decompose(mesh, muscle.origin_area, muscle.insertion_area,
                                             {.fibres = o.fibres, .segments = o.segments}),
               .origin = s.region(muscle.origin_region),
               .insertion = s.region(muscle.insertion_region)};
  const msk::wrapping::MuscleDeformer deformer(mesh, s.rest_lines[m], muscle.origin_area, muscle.insertion_area);
  for (const auto& f : s.frames)
    c.deformed.push_back(
        deformer.deform(f.lines[m], f.region_motions[c.origin], f.region_motions[c.insertion]).vertices);
  return c;
}

/// Per muscle and per frame (all muscles), ms.
struct Samples {
  std::vector<std::vector<double>> muscle;
  std::vector<double> frame;
};

/// Calls update(muscle, sweep frame) for every muscle, frame after frame: one untimed pass
/// over the sweep, then `frames` timed frames cycling over it.
Samples time_frames(size_t muscles, size_t sweep_frames, int frames,
                    const std::function<void(size_t, size_t)>& update) {
  if (sweep_frames == 0) throw std::invalid_argument("bench: the sweep has no frames");
  for (size_t k = 0; k < sweep_frames; ++k)
    for (size_t m = 0; m < muscles; ++m) update(m, k);
  Samples s{.muscle = std::vector<std::vector<double>>(muscles), .frame = {}};
  for (int n = 0; n < frames; ++n) {
    const size_t k = static_cast<size_t>(n) % sweep_frames;
    double total = 0;
    for (size_t m = 0; m < muscles; ++m) {
      const double ms = elapsed_ms([&] { update(m, k); });
      s.muscle[m].push_back(ms);
      total += ms;
    }
    s.frame.push_back(total);
  }
  return s;
}

/// The fields every per-frame line has: median, p90 and p99 of `ms`.
JsonLine line(const Sweep& s, const std::string& metric, const std::vector<double>& ms) {
  JsonLine j;
  j.add("bench", "fibres").add("metric", metric).add("value", median(ms)).add("unit", "ms").add("stat", "median");
  j.add("input", s.input).add("frames", static_cast<uint64_t>(ms.size()));
  j.add("median_ms", median(ms)).add("p90_ms", quantile(ms, 0.9)).add("p99_ms", quantile(ms, 0.99));
  return j;
}

/// Fibre points of one muscle's frame.
int64_t points_of(const MuscleCase& c) {
  return static_cast<int64_t>(c.set.binding.fibres()) * (c.set.binding.segments() + 1);
}

/// What one mode's lines say beyond the timings.
struct ModeInfo {
  std::string mode;  ///< "embedded" or "kinematic"
  double target_ms;  ///< for all muscles per frame, or 0 for none
  std::string note;
};

/// One line per muscle, then one for all muscles per frame.
void emit(const Sweep& s, const ModeInfo& info, const std::vector<MuscleCase>& cases, const Samples& t,
          const PerFrameOptions& o) {
  int64_t points = 0;
  for (size_t m = 0; m < cases.size(); ++m) {
    JsonLine j = line(s, info.mode + "_update_ms_per_muscle", t.muscle[m]);
    j.add("muscle", cases[m].name).add("fibres", o.fibres).add("points_per_fibre", o.segments + 1);
    j.add("surface_vertices", static_cast<int64_t>(cases[m].set.binding.vertex_count()));
    if (info.mode == "embedded")
      j.add("binding_coefficients", static_cast<uint64_t>(cases[m].set.binding.coefficient_count()));
    j.emit();
    points += points_of(cases[m]);
  }
  JsonLine j = line(s, info.mode + "_update_ms_per_frame", t.frame);
  j.add("muscles", static_cast<uint64_t>(cases.size())).add("fibres", o.fibres).add("points_per_fibre", o.segments + 1);
  j.add("points", points);
  if (info.target_ms > 0) j.add("target_ms", info.target_ms).add("meets_target", median(t.frame) <= info.target_ms);
  j.add("note", "all muscles one after the other per frame, one thread; " + info.note);
  j.emit();
}

}  // namespace

void run_per_frame_bench(const Sweep& s, const PerFrameOptions& o) {
  std::vector<MuscleCase> cases;
  for (size_t m = 0; m < s.model.muscles.size(); ++m) cases.push_back(prepare(s, m, o));
  std::vector<FibreFrame> out(cases.size());
  const auto embedded = time_frames(cases.size(), s.frames.size(), o.frames, [&](size_t m, size_t k) {
    cases[m].set.binding.evaluate(cases[m].deformed[k], out[m]);
  });
  for (const auto& f : out) keep(f.lengths.front());
  emit(s, {"embedded", o.target_ms, "surfaces deformed beforehand by the wrapping service's MuscleDeformer"}, cases,
       embedded, o);
  std::vector<msk::fibres::KinematicFibres> kinematic;
  for (const auto& c : cases)
    kinematic.emplace_back(msk::fibres::rest_frame(c.set), msk::fibres::seed_blending_parameter(c.name));
  const auto blended = time_frames(cases.size(), s.frames.size(), o.frames, [&](size_t m, size_t k) {
    const auto& motions = s.frames[k].region_motions;
    kinematic[m].evaluate(motions[cases[m].origin], motions[cases[m].insertion], out[m]);
  });
  for (const auto& f : out) keep(f.lengths.front());
  emit(s, {"kinematic", 0, "two-bone blending from the frame's origin and insertion bone motions"}, cases, blended, o);
}

}  // namespace bench
