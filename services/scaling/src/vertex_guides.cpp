#include "deformation.hpp"

#include <cmath>
#include <limits>

namespace msk::scaling::detail {

namespace {

const model::Muscle* muscle_of_mesh(const model::PatientModel& atlas, const std::string& mesh) {
  for (const auto& m : atlas.muscles)
    if (m.mesh_part == mesh) return &m;
  return nullptr;
}

// The distance of `p` to the nearest of `bones` (infinity when there are none).
double distance_to_bones(const SurfaceSet& set, const std::vector<int>& bones, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (int m : bones) best = std::min(best, set.tree(static_cast<size_t>(m)).closest_point(p).distance);
  return best;
}

}  // namespace

std::vector<Affine> vertex_guides(const SurfaceSet& set, const std::map<std::string, Affine>& fields) {
  const model::PatientModel& atlas = set.model();
  std::vector<Affine> out;
  for (const auto& part : atlas.meshes) {
    const model::Muscle* muscle = part.kind == model::PartKind::muscle ? muscle_of_mesh(atlas, part.name) : nullptr;
    const Eigen::Index n = part.mesh.vertex_count();
    if (muscle == nullptr || muscle->origin_region == muscle->insertion_region) {
      out.insert(out.end(), static_cast<size_t>(n), field_of(fields, part.region));
      continue;
    }
    const Affine fo = field_of(fields, muscle->origin_region), fi = field_of(fields, muscle->insertion_region);
    const auto to = set.bones_of(muscle->origin_region);
    const auto ti = set.bones_of(muscle->insertion_region);
    for (Eigen::Index v = 0; v < n; ++v) {
      const Eigen::Vector3d p = part.mesh.vertices.row(v).transpose();
      const double d_o = distance_to_bones(set, to, p), d_i = distance_to_bones(set, ti, p);
      // Inverse squared distance, guarded so a vertex on a bone takes that bone's map.
      const double wo = 1.0 / (d_o * d_o + 1e-8), wi = 1.0 / (d_i * d_i + 1e-8);
      const double s = std::isfinite(d_o) || std::isfinite(d_i) ? wo / (wo + wi) : 0.5;
      out.push_back({s * fo.a + (1 - s) * fi.a, s * fo.b + (1 - s) * fi.b});
    }
  }
  return out;
}

}  // namespace msk::scaling::detail
