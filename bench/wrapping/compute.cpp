// Per-frame deformation time of each muscle over a sweep, without and with bone
// impenetrability, and the CGAL ARAP peer on the same mesh and handles.
#include "compute.hpp"

#include "arap_peer.hpp"
#include "json_line.hpp"
#include "stats.hpp"

#include <wrapping/deformation.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace bench {
namespace {

using msk::wrapping::BoneObstacle;
using msk::wrapping::DeformationFrame;
using msk::wrapping::MuscleDeformer;

struct Worst {
  std::vector<double> ms;
  double volume_percent = 0, drift_mm = 0, penetrating_percent = 0;
  int inverted = 0;
  void add(const DeformationFrame& f, Eigen::Index vertices) {
    ms.push_back(1e3 * f.solve_time_s);
    volume_percent = std::max(volume_percent, std::abs(f.volume_error_percent));
    drift_mm = std::max(drift_mm, 1e3 * f.attachment_drift_m);
    inverted = std::max(inverted, f.inverted_triangles);
    if (f.penetrating_vertices >= 0)
      penetrating_percent = std::max(penetrating_percent, 100.0 * f.penetrating_vertices / double(vertices));
  }
};

void emit(const Sweep& s, const std::string& muscle, const char* metric, const Worst& w, Eigen::Index vertices,
          double target_ms, const ArapFigures* peer, const std::string& peer_error = {}) {
  const std::vector<double>& sorted = w.ms;
  double mean = 0;
  for (const double v : w.ms) mean += v / double(w.ms.size());
  JsonLine j;
  j.add("bench", "wrapping")
      .add("metric", metric)
      .add("value", mean)
      .add("unit", "ms")
      .add("input", s.input)
      .add("muscle", muscle)
      .add("vertices", static_cast<int64_t>(vertices))
      .add("frames", static_cast<int64_t>(w.ms.size()))
      .add("median_ms", median(sorted))
      .add("p99_ms", quantile(sorted, 0.99))
      .add("max_volume_error_percent", w.volume_percent)
      .add("max_attachment_drift_mm", w.drift_mm)
      .add("max_inverted_triangles", w.inverted)
      .add("max_penetrating_percent", w.penetrating_percent)
      .add("target_ms", target_ms);
  if (peer != nullptr)
    j.add("peer", "CGAL Surface_mesh_deformation ARAP")
        .add("peer_value", peer->ms_per_frame)
        .add("peer_median_ms", peer->median_ms_per_frame)
        .add("peer_iterations", peer->iterations)
        .add("peer_preprocess_ms", peer->preprocess_ms)
        .add("peer_max_volume_error_percent", peer->max_volume_error_percent);
  if (!peer_error.empty()) j.add("peer", "CGAL Surface_mesh_deformation ARAP").add("peer_error", peer_error);
  j.emit();
}

}  // namespace

void run_deformation_bench(const Sweep& s, const DeformBenchOptions& options) {
  const auto stride = static_cast<size_t>(std::max(options.frame_stride, 1));
  const bool peer = options.peer;
  bool found = options.muscle.empty();
  std::vector<BoneObstacle> bone_slots;
  std::vector<size_t> bone_regions;
  for (const auto& [region, tree] : s.bones) {
    bone_slots.push_back({tree.get(), {}});
    bone_regions.push_back(s.region(region));
  }
  for (size_t m = 0; m < s.model.muscles.size(); ++m) {
    const auto& muscle = s.model.muscles[m];
    if (!options.muscle.empty() && muscle.name != options.muscle) continue;
    found = true;
    const auto& mesh = s.model.find_mesh(muscle.mesh_part)->mesh;
    const size_t o = s.region(muscle.origin_region), in = s.region(muscle.insertion_region);
    const MuscleDeformer off(mesh, s.rest_lines[m], muscle.origin_area, muscle.insertion_area);
    const MuscleDeformer on(mesh, s.rest_lines[m], muscle.origin_area, muscle.insertion_area,
                            {.bone_impenetrability = true});
    std::vector<std::vector<double>> clearance;
    for (auto& slot : bone_slots) {
      clearance.push_back(on.clearance(*slot.tree));
      slot.clearance_m = clearance.back();
    }
    Worst w_off, w_on;
    std::vector<Eigen::Index> handles;
    for (size_t i = 0; i < off.attachment().size(); ++i)
      if (off.attachment()[i] >= 0) handles.push_back(static_cast<Eigen::Index>(i));
    std::vector<std::vector<Eigen::Vector3d>> targets;
    for (size_t k = 0; k < s.frames.size() * static_cast<size_t>(std::max(options.repeat, 1)); k += stride) {
      const auto& f = s.frames[k % s.frames.size()];
      if (options.plain)
        w_off.add(off.deform(f.lines[m], f.region_motions[o], f.region_motions[in]), mesh.vertex_count());
      for (size_t b = 0; b < bone_slots.size(); ++b) bone_slots[b].motion = f.region_motions[bone_regions[b]];
      if (options.impenetrable)
        w_on.add(on.deform(f.lines[m], f.region_motions[o], f.region_motions[in], bone_slots), mesh.vertex_count());
      std::vector<Eigen::Vector3d> t;
      for (const Eigen::Index h : handles) {
        const auto& motion = off.attachment()[static_cast<size_t>(h)] == 0 ? f.region_motions[o] : f.region_motions[in];
        t.push_back(motion * Eigen::Vector3d(mesh.vertices.row(h).transpose()));
      }
      targets.push_back(std::move(t));
    }
    ArapFigures arap;
    std::string peer_error;
    if (peer) try {
        arap = run_arap_peer(mesh, handles, targets, 5);
      } catch (const std::exception& e) {
        peer_error = e.what();  // CGAL's Surface_mesh refuses some meshes ours takes (non-manifold vertices)
      }
    // The targets of issue 24: 4 muscles x 200 Hz on one core, and 5 ms with impenetrability.
    if (options.plain)
      emit(s, muscle.name, "deform_ms_per_frame", w_off, mesh.vertex_count(), 1.0,
           peer && peer_error.empty() ? &arap : nullptr, peer_error);
    if (options.impenetrable)
      emit(s, muscle.name, "deform_impenetrable_ms_per_frame", w_on, mesh.vertex_count(), 5.0, nullptr);
  }
  if (!found) throw std::invalid_argument("no muscle '" + options.muscle + "' in the sweep's model");
}

}  // namespace bench
