// MuscleDeformer::deform: guidance from the current line frames, the gradient-domain solve by
// back-substitution, the exact volume line search, bone push-out passes and the diagnostics.
#include "deformation_impl.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace msk::wrapping {

using geometry::VertexMatrix;

namespace {

/// The bone containing x (its index) and the pushed-out target, or -1.
int inside_bone(const Eigen::Vector3d& x, std::span<const BoneObstacle> bones, double margin,
                Eigen::Vector3d* target) {
  for (size_t b = 0; b < bones.size(); ++b) {
    const Eigen::Vector3d p = bones[b].motion.inverse() * x;
    if (!bones[b].tree->inside(p)) continue;
    if (target != nullptr) {
      const auto c = bones[b].tree->closest_point(p);
      const Eigen::Vector3d out = c.distance > 0 ? Eigen::Vector3d((c.point - p) / c.distance) : Eigen::Vector3d::Zero();
      *target = bones[b].motion * Eigen::Vector3d(c.point + margin * out);
    }
    return static_cast<int>(b);
  }
  return -1;
}

}  // namespace

DeformationFrame MuscleDeformer::deform(const std::vector<std::vector<Eigen::Vector3d>>& current_lines,
                                        const model::Pose& origin_motion, const model::Pose& insertion_motion,
                                        std::span<const BoneObstacle> bones) const {
  constexpr const char* kWhere = "MuscleDeformer::deform";
  const auto start = std::chrono::steady_clock::now();
  const Impl& m = *impl_;
  const auto& o = m.options;
  if (current_lines.size() != m.lines.size())
    throw std::invalid_argument(std::string(kWhere) + ": " + std::to_string(current_lines.size()) +
                                " current lines for " + std::to_string(m.lines.size()) + " rest lines");
  detail::check_pose(origin_motion, "origin");
  detail::check_pose(insertion_motion, "insertion");
  for (size_t b = 0; b < bones.size(); ++b)
    if (bones[b].tree == nullptr || !bones[b].tree->closed())
      throw std::invalid_argument(std::string(kWhere) + ": bone " + std::to_string(b) +
                                  (bones[b].tree == nullptr ? " has no tree" : " is not a closed surface"));
  for (size_t b = 0; b < bones.size(); ++b) detail::check_pose(bones[b].motion, "bone");
  std::vector<detail::FramedLine> lines;
  std::vector<double> stretch;
  for (size_t l = 0; l < current_lines.size(); ++l) {
    lines.push_back(detail::current_line(detail::resampled(current_lines[l], o.line_points, l, kWhere), m.lines[l],
                                         origin_motion.rotation, insertion_motion.rotation));
    stretch.push_back(lines.back().length / m.lines[l].length);
  }

  // Guidance: per vertex the local map A, the rotation R and the guidance position.
  const Eigen::Index n = m.n();
  const auto nv = static_cast<size_t>(n);
  std::vector<Eigen::Matrix3d> local(nv), rotation(nv);
  VertexMatrix guide(n, 3), target(n, 3);
  for (size_t i = 0; i < nv; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    if (m.attachment[i] >= 0) {
      const model::Pose& bone = m.attachment[i] == 0 ? origin_motion : insertion_motion;
      rotation[i] = local[i] = bone.rotation.toRotationMatrix();
      target.row(r) = (bone * Eigen::Vector3d(m.rest.row(r).transpose())).transpose();
      guide.row(r) = target.row(r);
      continue;
    }
    const auto l = static_cast<size_t>(m.line_of[i]);
    Eigen::Vector3d p;
    Eigen::Matrix3d f;
    detail::evaluate(lines[l], m.u[i], p, f);
    const double s = stretch[l];
    const Eigen::Vector3d scale(s, 1 / std::sqrt(s), 1 / std::sqrt(s));
    rotation[i] = f * m.rest_frame[i].transpose();
    local[i] = f * scale.asDiagonal() * m.rest_frame[i].transpose();
    guide.row(r) = (p + f * scale.cwiseProduct(m.offset[i])).transpose();
    target.row(r).setZero();
  }
  Eigen::MatrixXd rhs = o.guidance_weight * Eigen::MatrixXd(guide) + o.attachment_weight * Eigen::MatrixXd(target);
  for (const auto& [a, b] : m.edges) {
    const Eigen::Vector3d e = 0.5 * (local[static_cast<size_t>(a)] + local[static_cast<size_t>(b)]) *
                              Eigen::Vector3d((m.rest.row(a) - m.rest.row(b)).transpose());
    rhs.row(a) += e.transpose();
    rhs.row(b) -= e.transpose();
  }

  DeformationFrame out;
  VertexMatrix x = m.solve(rhs, nullptr);
  if (o.preserve_volume) out.iterations += m.restore_volume(x, nullptr);
  const auto count_inside = [&](const VertexMatrix& v) {
    int count = 0;
    for (size_t i = 0; i < nv; ++i)
      if (m.attachment[i] < 0 &&
          inside_bone(v.row(static_cast<Eigen::Index>(i)).transpose(), bones, 0, nullptr) >= 0)
        ++count;
    return count;
  };
  if (!bones.empty()) out.penetrating_before = count_inside(x);
  if (!bones.empty() && o.bone_impenetrability && out.penetrating_before > 0) {
    Impl::LowRank lr;
    std::vector<int> slot(nv, -1);
    for (int pass = 0; pass < o.collision_passes; ++pass) {
      bool grew = false, moved = false;
      for (size_t i = 0; i < nv; ++i) {
        Eigen::Vector3d t;
        if (m.attachment[i] >= 0 || inside_bone(x.row(static_cast<Eigen::Index>(i)).transpose(), bones,
                                                o.collision_margin_m, &t) < 0)
          continue;
        if (slot[i] < 0) {
          slot[i] = static_cast<int>(lr.vertex.size());
          lr.vertex.push_back(static_cast<Eigen::Index>(i));
          lr.target.push_back(t);
          grew = true;
        } else {
          lr.target[static_cast<size_t>(slot[i])] = t;  // still inside: push from where it is now
          moved = true;
        }
      }
      if (!grew && !moved) break;
      if (grew) m.rebuild(lr);
      Eigen::MatrixXd b = rhs;
      for (size_t k = 0; k < lr.vertex.size(); ++k) b.row(lr.vertex[k]) += o.collision_weight * lr.target[k].transpose();
      x = m.solve(b, &lr);
      if (o.preserve_volume) out.iterations += m.restore_volume(x, &lr);
      ++out.iterations;
    }
  }
  if (!bones.empty()) out.penetrating_vertices = count_inside(x);

  out.volume_m3 = detail::volume(x, m.triangles, x.colwise().mean().transpose());
  out.volume_error_percent = 100 * (out.volume_m3 - m.rest_volume) / m.rest_volume;
  for (size_t i = 0; i < nv; ++i)
    if (m.attachment[i] >= 0) {
      const auto r = static_cast<Eigen::Index>(i);
      out.attachment_drift_m = std::max(out.attachment_drift_m, (x.row(r) - target.row(r)).norm());
    }
  const auto normals = detail::triangle_normals(x, m.triangles);
  for (Eigen::Index f = 0; f < m.triangles.rows(); ++f) {
    const auto tri = m.triangles.row(f);
    const Eigen::Matrix3d r = rotation[static_cast<size_t>(tri(0))] + rotation[static_cast<size_t>(tri(1))] +
                              rotation[static_cast<size_t>(tri(2))];
    if (normals[static_cast<size_t>(f)].dot(r * m.rest_normals[static_cast<size_t>(f)]) < 0) ++out.inverted_triangles;
  }
  out.vertices = std::move(x);
  out.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace msk::wrapping
