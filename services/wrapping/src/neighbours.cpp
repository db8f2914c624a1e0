// Neighbouring muscles from their rest surfaces: bounding boxes first, then closest points.
#include <wrapping/neighbours.hpp>

#include <geometry/aabb_tree.hpp>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace msk::wrapping {
namespace {

/// Whether some vertex of `a` lies within `distance` of `b`'s surface or inside it.
bool touches(const geometry::TriangleMesh& a, const geometry::AabbTree& b, double distance) {
  Eigen::AlignedBox3d reach = b.bounds();
  reach.extend(b.bounds().min() - Eigen::Vector3d::Constant(distance));
  reach.extend(b.bounds().max() + Eigen::Vector3d::Constant(distance));
  for (Eigen::Index i = 0; i < a.vertex_count(); ++i) {
    const Eigen::Vector3d p = a.vertices.row(i).transpose();
    if (!reach.contains(p)) continue;
    if (b.closed() ? b.signed_distance(p).value <= distance : b.closest_point(p).distance <= distance) return true;
  }
  return false;
}

}  // namespace

std::vector<std::pair<size_t, size_t>> neighbouring_muscles(const model::PatientModel& model, double distance_m) {
  if (!(distance_m >= 0) || !std::isfinite(distance_m))
    throw std::invalid_argument("neighbouring_muscles: the distance must be finite and non-negative");
  std::vector<const geometry::TriangleMesh*> meshes;
  std::vector<std::unique_ptr<geometry::AabbTree>> trees;
  for (const auto& m : model.muscles) {
    const auto* part = model.find_mesh(m.mesh_part);
    if (part == nullptr)
      throw std::invalid_argument("neighbouring_muscles: muscle " + m.name + " has no mesh part " + m.mesh_part);
    meshes.push_back(&part->mesh);
    trees.push_back(std::make_unique<geometry::AabbTree>(part->mesh));
  }
  std::vector<std::pair<size_t, size_t>> out;
  for (size_t i = 0; i < meshes.size(); ++i)
    for (size_t j = i + 1; j < meshes.size(); ++j)
      if (touches(*meshes[i], *trees[j], distance_m) || touches(*meshes[j], *trees[i], distance_m))
        out.emplace_back(i, j);
  return out;
}

}  // namespace msk::wrapping
