// MuscleDeformer's guidance of a frame: the current lines' frames, per vertex the local map
// (rotation and stretch) and guidance position, and the system's right-hand side.
#include "deformation_impl.hpp"

#include <cmath>

namespace msk::wrapping {

MuscleDeformer::Impl::Guidance MuscleDeformer::Impl::guidance(
    const std::vector<std::vector<Eigen::Vector3d>>& current_lines, const model::Pose& origin_motion,
    const model::Pose& insertion_motion) const {
  constexpr const char* kWhere = "MuscleDeformer::deform";
  std::vector<detail::FramedLine> now;
  std::vector<double> stretch;
  for (size_t l = 0; l < current_lines.size(); ++l) {
    now.push_back(detail::current_line(detail::resampled(current_lines[l], options.line_points, l, kWhere), lines[l],
                                       origin_motion.rotation, insertion_motion.rotation));
    stretch.push_back(now.back().length / lines[l].length);
  }

  const Eigen::Index count = n();
  const auto nv = static_cast<size_t>(count);
  std::vector<Eigen::Matrix3d> local(nv), rotation(nv);
  VertexMatrix guide(count, 3), target(count, 3);
  for (size_t i = 0; i < nv; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    if (attachment[i] >= 0) {
      const model::Pose& bone = attachment[i] == 0 ? origin_motion : insertion_motion;
      rotation[i] = local[i] = bone.rotation.toRotationMatrix();
      target.row(r) = (bone * Eigen::Vector3d(rest.row(r).transpose())).transpose();
      guide.row(r) = target.row(r);
      continue;
    }
    const auto l = static_cast<size_t>(line_of[i]);
    Eigen::Vector3d p;
    Eigen::Matrix3d f;
    detail::evaluate(now[l], u[i], p, f);
    const double s = stretch[l];
    const Eigen::Vector3d scale(s, 1 / std::sqrt(s), 1 / std::sqrt(s));
    rotation[i] = f * rest_frame[i].transpose();
    local[i] = f * scale.asDiagonal() * rest_frame[i].transpose();
    guide.row(r) = (p + f * scale.cwiseProduct(offset[i])).transpose();
    target.row(r).setZero();
    if (const double w = bone_blend[i]; w > 0) {
      const model::Pose& bone = near_bone[i] == 0 ? origin_motion : insertion_motion;
      const Eigen::Matrix3d rb = bone.rotation.toRotationMatrix();
      rotation[i] = (1 - w) * rotation[i] + w * rb;
      local[i] = (1 - w) * local[i] + w * rb;
      guide.row(r) = (1 - w) * guide.row(r) + w * (bone * Eigen::Vector3d(rest.row(r).transpose())).transpose();
    }
  }
  Eigen::MatrixXd rhs =
      options.guidance_weight * Eigen::MatrixXd(guide) + options.attachment_weight * Eigen::MatrixXd(target);
  for (const auto& [a, b] : edges) {
    const Eigen::Vector3d e = 0.5 * (local[static_cast<size_t>(a)] + local[static_cast<size_t>(b)]) *
                              Eigen::Vector3d((rest.row(a) - rest.row(b)).transpose());
    rhs.row(a) += e.transpose();
    rhs.row(b) -= e.transpose();
  }

  return {std::move(rotation), std::move(target), std::move(rhs)};
}

}  // namespace msk::wrapping
