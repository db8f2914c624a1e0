#include "constraints.hpp"

#include <Eigen/Geometry>

namespace msk::scaling::detail {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

void add_anchor(LinearConstraint& c, const Anchor& a, double sign) {
  for (size_t k = 0; k < 3; ++k) {
    c.vertex[static_cast<size_t>(c.terms)] = a.vertex[k];
    c.coefficient[static_cast<size_t>(c.terms)] = sign * a.bary[static_cast<Eigen::Index>(k)];
    ++c.terms;
  }
}

// Two anchors whose surface points keep their rest difference under the mean local map of
// `u` and `v`.
LinearConstraint offset_pair(const SurfaceSet& set, const Anchor& a, const Anchor& b, Eigen::Index u, Eigen::Index v,
                             double w) {
  LinearConstraint c{.offset = set.surface_point(a, set.rest()) - set.surface_point(b, set.rest()),
                     .local_u = u,
                     .local_v = v,
                     .weight = w};
  add_anchor(c, a, 1.0);
  add_anchor(c, b, -1.0);
  return c;
}

Eigen::AlignedBox3d box_of(const geometry::TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (Eigen::Index v = 0; v < mesh.vertex_count(); ++v) box.extend(mesh.vertices.row(v).transpose());
  return box;
}

}  // namespace

std::vector<LinearConstraint> landmark_constraints(const SurfaceSet& set, const Targets& targets,
                                                   const LaplacianOptions& o) {
  std::vector<LinearConstraint> out;
  for (const auto& t : targets.points) {
    const auto bones = set.bones_of(t.region);
    if (bones.empty()) continue;
    const Anchor a = set.anchor_to_meshes(bones, t.atlas);
    LinearConstraint c{.base = t.target,
                       .offset = -a.offset,
                       .local_u = a.nearest,
                       .local_v = a.nearest,
                       .weight = o.landmark_weight * std::sqrt(t.weight)};
    add_anchor(c, a, 1.0);
    out.push_back(c);
  }
  return out;
}

std::vector<LinearConstraint> attachment_constraints(const SurfaceSet& set, const LaplacianOptions& o) {
  std::vector<LinearConstraint> out;
  const auto& model = set.model();
  for (const auto& muscle : model.muscles) {
    int mesh = -1;
    for (size_t m = 0; m < model.meshes.size(); ++m)
      if (model.meshes[m].name == muscle.mesh_part) mesh = static_cast<int>(m);
    if (mesh < 0) continue;
    auto bind = [&](const std::vector<model::Landmark>& area, const std::string& region) {
      const auto bones = set.bones_of(region);
      if (bones.empty()) return;
      for (const auto& p : area) {
        const Anchor on_muscle = set.anchor_to_mesh(mesh, p.position);
        const Anchor on_bone = set.anchor_to_meshes(bones, p.position);
        if (on_bone.offset.norm() > o.attachment_max_distance_m) continue;
        out.push_back(offset_pair(set, on_muscle, on_bone, on_bone.nearest, on_bone.nearest, o.attachment_weight));
      }
    };
    bind(muscle.origin_area, muscle.origin_region);
    bind(muscle.insertion_area, muscle.insertion_region);
  }
  return out;
}

std::vector<LinearConstraint> inter_surface_constraints(const SurfaceSet& set, const LaplacianOptions& o) {
  std::vector<LinearConstraint> out;
  const auto& meshes = set.model().meshes;
  std::vector<Eigen::AlignedBox3d> boxes;
  for (const auto& part : meshes) boxes.push_back(box_of(part.mesh));
  const Vector3d pad = Vector3d::Constant(o.surface_gap_m);
  for (size_t s = 0; s < meshes.size(); ++s)
    for (size_t t = 0; t < meshes.size(); ++t) {
      if (s == t) continue;
      // Bone pairs once (s < t); a muscle checks every other surface.
      if (meshes[s].kind != model::PartKind::muscle && (t < s || meshes[t].kind == model::PartKind::muscle)) continue;
      const Eigen::AlignedBox3d near_t(boxes[t].min() - pad, boxes[t].max() + pad);
      if (!near_t.intersects(boxes[s])) continue;
      int taken = 0;
      for (Eigen::Index v = 0; v < meshes[s].mesh.vertex_count(); ++v) {
        const Vector3d p = meshes[s].mesh.vertices.row(v).transpose();
        if (!near_t.contains(p)) continue;
        const Anchor on_t = set.anchor_to_mesh(static_cast<int>(t), p);
        if (on_t.offset.norm() >= o.surface_gap_m || taken++ % std::max(1, o.surface_stride) != 0) continue;
        const Eigen::Index sv = set.offset(s) + v;
        const Anchor on_s{.vertex = {sv, sv, sv}, .bary = {1.0, 0.0, 0.0}, .nearest = sv, .mesh = static_cast<int>(s)};
        out.push_back(offset_pair(set, on_s, on_t, sv, on_t.nearest, o.surface_weight));
      }
    }
  return out;
}

}  // namespace msk::scaling::detail
