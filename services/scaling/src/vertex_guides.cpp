#include "deformation.hpp"

#include <geometry/aabb_tree.hpp>

#include <cmath>
#include <limits>
#include <memory>

namespace msk::scaling::detail {

namespace {

const model::Muscle* muscle_of_mesh(const model::PatientModel& atlas, const std::string& mesh) {
  for (const auto& m : atlas.muscles)
    if (m.mesh_part == mesh) return &m;
  return nullptr;
}

// The closest-bone distance of `p` to `region`'s bones (infinity when it has none).
double distance_to_bones(const std::vector<const geometry::AabbTree*>& trees, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto* t : trees) best = std::min(best, t->closest_point(p).distance);
  return best;
}

}  // namespace

std::vector<Affine> vertex_guides(const model::PatientModel& atlas, const std::map<std::string, Affine>& fields) {
  std::map<std::string, std::vector<const geometry::AabbTree*>> bone_trees;
  std::vector<std::unique_ptr<geometry::AabbTree>> owned;
  for (const auto& part : atlas.meshes)
    if (part.kind == model::PartKind::bone) {
      owned.push_back(std::make_unique<geometry::AabbTree>(part.mesh));
      bone_trees[part.region].push_back(owned.back().get());
    }
  auto field = [&](const std::string& region) {
    const auto it = fields.find(region);
    return it == fields.end() ? Affine{} : it->second;
  };
  std::vector<Affine> out;
  for (const auto& part : atlas.meshes) {
    const model::Muscle* muscle = part.kind == model::PartKind::muscle ? muscle_of_mesh(atlas, part.name) : nullptr;
    const Eigen::Index n = part.mesh.vertex_count();
    if (muscle == nullptr || muscle->origin_region == muscle->insertion_region) {
      out.insert(out.end(), static_cast<size_t>(n), field(part.region));
      continue;
    }
    const Affine fo = field(muscle->origin_region), fi = field(muscle->insertion_region);
    const auto& to = bone_trees[muscle->origin_region];
    const auto& ti = bone_trees[muscle->insertion_region];
    for (Eigen::Index v = 0; v < n; ++v) {
      const Eigen::Vector3d p = part.mesh.vertices.row(v).transpose();
      const double d_o = distance_to_bones(to, p), d_i = distance_to_bones(ti, p);
      // Inverse squared distance, guarded so a vertex on a bone takes that bone's map.
      const double wo = 1.0 / (d_o * d_o + 1e-8), wi = 1.0 / (d_i * d_i + 1e-8);
      const double s = std::isfinite(d_o) || std::isfinite(d_i) ? wo / (wo + wi) : 0.5;
      out.push_back({s * fo.a + (1 - s) * fi.a, s * fo.b + (1 - s) * fi.b});
    }
  }
  return out;
}

}  // namespace msk::scaling::detail
