#include "report.hpp"

#include <geometry/validation.hpp>

#include <sys/resource.h>

#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>

namespace msk::scaling {
namespace detail {
namespace {

using Eigen::Vector3d;

struct BoneTrees {
  std::vector<std::unique_ptr<geometry::AabbTree>> trees;
  explicit BoneTrees(const model::PatientModel& m) {
    for (const auto& part : m.meshes)
      if (part.kind == model::PartKind::bone) {
        auto t = std::make_unique<geometry::AabbTree>(part.mesh);
        if (t->closed()) trees.push_back(std::move(t));
      }
  }
  int64_t inside_count(const geometry::TriangleMesh& mesh) const {
    int64_t n = 0;
    for (Eigen::Index v = 0; v < mesh.vertex_count(); ++v) {
      const Vector3d p = mesh.vertices.row(v).transpose();
      for (const auto& t : trees)
        if (t->side(p) == geometry::Side::inside) {
          ++n;
          break;
        }
    }
    return n;
  }
};

// Attachment drift: an attachment point carried by its bone against the same point carried by
// the muscle surface (its rest anchor on the muscle, the offset turned by the bone's map).
// Points farther than `max_distance` from their bone are not attachments of this atlas
// (the bone is missing): they are counted in `unattached` instead.
void attachment_drift(const model::Muscle& atlas_m, const model::Muscle& scaled_m, int mesh, const SurfaceSet& set,
                      const geometry::VertexMatrix& scaled, const Deformation& d, double max_distance,
                      MuscleChange& out, int& unattached) {
  double sum = 0, max = 0;
  int n = 0;
  auto add = [&](const std::vector<model::Landmark>& a0, const std::vector<model::Landmark>& a1,
                 const std::string& region) {
    const auto bones = set.bones_of(region);
    for (size_t i = 0; i < a0.size() && i < a1.size(); ++i) {
      if (bones.empty() || set.anchor_to_meshes(bones, a0[i].position).offset.norm() > max_distance) {
        ++unattached;
        continue;
      }
      const Anchor on_muscle = set.anchor_to_mesh(mesh, a0[i].position);
      const Vector3d by_muscle =
          set.surface_point(on_muscle, scaled) + d.jacobian(a0[i].position, region) * on_muscle.offset;
      const double drift = (by_muscle - a1[i].position).norm();
      sum += drift;
      max = std::max(max, drift);
      ++n;
    }
  };
  add(atlas_m.origin_area, scaled_m.origin_area, atlas_m.origin_region);
  add(atlas_m.insertion_area, scaled_m.insertion_area, atlas_m.insertion_region);
  out.attachment_drift_max_m = max;
  out.attachment_drift_mean_m = n > 0 ? sum / n : 0.0;
}

}  // namespace

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux reports KiB
}

ScalingReport measure(const model::PatientModel& atlas, const model::PatientModel& scaled, const Targets& targets,
                      const Deformation& d, const SurfaceSet& set, double attachment_max_distance_m) {
  ScalingReport r;
  r.warnings = targets.warnings;
  r.vertices = d.vertices;
  r.constraints = d.constraints;
  double sq = 0;
  for (const auto& t : targets.points) {
    const double dist = (d.point(t.atlas, t.region) - t.target).norm();
    r.landmarks.push_back({t.name, dist});
    sq += dist * dist;
    r.landmark_max_m = std::max(r.landmark_max_m, dist);
  }
  r.landmark_rms_m = targets.points.empty() ? 0.0 : std::sqrt(sq / static_cast<double>(targets.points.size()));
  const BoneTrees before(atlas), after(scaled);
  geometry::VertexMatrix stacked(set.vertex_count(), 3);
  for (size_t m = 0; m < scaled.meshes.size(); ++m)
    stacked.middleRows(set.offset(m), scaled.meshes[m].mesh.vertex_count()) = scaled.meshes[m].mesh.vertices;
  for (size_t i = 0; i < atlas.muscles.size(); ++i) {
    const auto* m0 = atlas.find_mesh(atlas.muscles[i].mesh_part);
    const auto* m1 = scaled.find_mesh(scaled.muscles[i].mesh_part);
    if (m0 == nullptr || m1 == nullptr) continue;
    MuscleChange c{.name = atlas.muscles[i].name};
    const double v0 = geometry::enclosed_volume(m0->mesh);
    c.volume_change_percent = v0 != 0 ? 100.0 * (geometry::enclosed_volume(m1->mesh) / v0 - 1.0) : 0.0;
    c.inside_bone_before = before.inside_count(m0->mesh);
    c.inside_bone_after = after.inside_count(m1->mesh);
    const int mesh = static_cast<int>(m0 - atlas.meshes.data());
    int unattached = 0;
    attachment_drift(atlas.muscles[i], scaled.muscles[i], mesh, set, stacked, d, attachment_max_distance_m, c,
                     unattached);
    if (unattached > 0)
      r.warnings.push_back("muscle '" + c.name + "': " + std::to_string(unattached) +
                           " attachment points are more than " + std::to_string(attachment_max_distance_m * 1e3) +
                           " mm from their bone (a bone the atlas lacks?): not constrained");
    r.muscles.push_back(c);
  }
  r.peak_rss_mb = peak_rss_mb();
  return r;
}

}  // namespace detail

std::string to_text(const ScalingReport& r) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(2);
  o << "scaling (" << to_string(r.method) << "): " << r.vertices << " vertices, " << r.constraints << " constraints, "
    << r.seconds << " s (+ report " << r.report_seconds << " s), peak " << std::setprecision(0) << r.peak_rss_mb
    << " MB\n"
    << std::setprecision(2);
  if (r.decimation_seconds > 0) o << "of which decimation: " << r.decimation_seconds << " s\n";
  o << "landmark residuals: rms " << r.landmark_rms_m * 1e3 << " mm, max " << r.landmark_max_m * 1e3 << " mm\n";
  for (const auto& l : r.landmarks) o << "  " << l.name << ": " << l.distance_m * 1e3 << " mm\n";
  for (const auto& m : r.muscles)
    o << "muscle " << m.name << ": volume " << std::showpos << m.volume_change_percent << std::noshowpos
      << " %, vertices inside bone " << m.inside_bone_before << " -> " << m.inside_bone_after
      << ", attachment drift max " << m.attachment_drift_max_m * 1e3 << " mm (mean " << m.attachment_drift_mean_m * 1e3
      << " mm)\n";
  for (const auto& w : r.warnings) o << "warning: " << w << "\n";
  return o.str();
}

}  // namespace msk::scaling
