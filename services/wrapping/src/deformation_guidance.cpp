// MuscleDeformer's guidance of a frame: the current lines' frames, per vertex the local map
// (rotation and stretch) and guidance position, and the system's right-hand side.
#include "deformation_impl.hpp"

#include <cmath>

namespace msk::wrapping {

MuscleDeformer::Impl::Guidance MuscleDeformer::Impl::guidance(
    const std::vector<std::vector<Eigen::Vector3d>>& current_lines, const model::Pose& origin_motion,
    const model::Pose& insertion_motion, bool with_volume_gradient) const {
  constexpr const char* kWhere = "MuscleDeformer::deform";
  std::vector<detail::FramedLine> now;
  now.reserve(current_lines.size());
  std::vector<detail::LineEvaluator> at;
  at.reserve(current_lines.size());
  std::vector<double> along, across;  // per line: stretch along it and the volume-keeping one across
  for (size_t l = 0; l < current_lines.size(); ++l) {
    now.push_back(detail::current_line(detail::resampled(current_lines[l], options.line_points, l, kWhere), lines[l],
                                       origin_motion.rotation, insertion_motion.rotation));
    at.emplace_back(now.back());
    along.push_back(now.back().length / lines[l].length);
    across.push_back(1 / std::sqrt(along.back()));
  }
  const std::array<Eigen::Matrix3d, 2> bone_rotation{origin_motion.rotation.toRotationMatrix(),
                                                     insertion_motion.rotation.toRotationMatrix()};
  const std::array<Eigen::Vector3d, 2> bone_translation{origin_motion.translation, insertion_motion.translation};

  const Eigen::Index count = n();
  const auto nv = static_cast<size_t>(count);
  std::vector<Eigen::Matrix3d> local(nv), rotation(nv);
  // Rows are read and written through the row-major arrays: Eigen's row blocks of dynamic
  // matrices cost more than the arithmetic in loops this short.
  VertexMatrix guide(count, 3), target = VertexMatrix::Zero(count, 3);
  const auto put = [](VertexMatrix& m, size_t i, const Eigen::Vector3d& v) {
    double* d = m.data() + 3 * i;
    d[0] = v.x(), d[1] = v.y(), d[2] = v.z();
  };
  // Rest vertex i carried by bone b (0 origin, 1 insertion).
  const auto with_bone = [&](size_t b, size_t i) {
    const double* d = rest.data() + 3 * i;
    return Eigen::Vector3d(bone_rotation[b] * Eigen::Vector3d(d[0], d[1], d[2]) + bone_translation[b]);
  };
  for (size_t i = 0; i < nv; ++i) {
    if (attachment[i] >= 0) {
      const auto b = static_cast<size_t>(attachment[i]);
      rotation[i] = local[i] = bone_rotation[b];
      const Eigen::Vector3d t = with_bone(b, i);
      put(target, i, t);
      put(guide, i, t);
      continue;
    }
    const auto l = static_cast<size_t>(line_of[i]);
    Eigen::Vector3d p;
    Eigen::Matrix3d f;
    at[l].at(u[i], p, f);
    const double s = along[l], c = across[l];
    rotation[i] = f * rest_frame_transposed[i];
    // f diag(s, c, c) Rᵀ = c f Rᵀ + (s − c) f e₁ (R e₁)ᵀ
    local[i] = c * rotation[i] + (s - c) * f.col(0) * rest_tangent[i].transpose();
    const Eigen::Vector3d scaled(s * offset[i].x(), c * offset[i].y(), c * offset[i].z());
    Eigen::Vector3d g = p + f * scaled;
    if (const double w = bone_blend[i]; w > 0) {
      const auto b = static_cast<size_t>(near_bone[i]);
      rotation[i] = (1 - w) * rotation[i] + w * bone_rotation[b];
      local[i] = (1 - w) * local[i] + w * bone_rotation[b];
      g = (1 - w) * g + w * with_bone(b, i);
    }
    put(guide, i, g);
  }
  std::vector<Eigen::Vector3d> guided_normal(static_cast<size_t>(triangles.rows()));
  const int32_t* tri = triangles.data();
  for (size_t f = 0; f < guided_normal.size(); ++f) {
    const auto i = static_cast<size_t>(tri[3 * f]), j = static_cast<size_t>(tri[3 * f + 1]),
               k = static_cast<size_t>(tri[3 * f + 2]);
    guided_normal[f] = (rotation[i] + rotation[j] + rotation[k]) * rest_normals[f];
  }
  VertexMatrix rhs = options.guidance_weight * guide + options.attachment_weight * target;
  double* out = rhs.data();
  for (size_t e = 0; e < edges.size(); ++e) {
    const auto a = static_cast<size_t>(edges[e][0]), b = static_cast<size_t>(edges[e][1]);
    const Eigen::Vector3d v = 0.5 * ((local[a] + local[b]) * edge_vector[e]);
    double *ra = out + 3 * a, *rb = out + 3 * b;
    ra[0] += v.x(), ra[1] += v.y(), ra[2] += v.z();
    rb[0] -= v.x(), rb[1] -= v.y(), rb[2] -= v.z();
  }

  VertexMatrix gradient;
  if (with_volume_gradient) {
    detail::volume_and_gradient(guide, triangles, guide.colwise().mean().transpose(), gradient);
    for (size_t i = 0; i < nv; ++i)
      if (attachment[i] >= 0) gradient.row(static_cast<Eigen::Index>(i)).setZero();
  }
  return {std::move(guided_normal), std::move(target), std::move(rhs), std::move(gradient)};
}

}  // namespace msk::wrapping
