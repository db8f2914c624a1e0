// Re-evaluation of bound fibres on a deformed surface.
#include <fibres/surface_binding.hpp>

#include "binding_builder.hpp"

#include <Eigen/Geometry>

#include <stdexcept>
#include <string>

namespace msk::fibres {

Eigen::Matrix3d vertex_frame(const geometry::VertexMatrix& v, const EndBinding& end) {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (const auto& t : end.ring) {
    const Eigen::Vector3d a = v.row(t(0)).transpose(), b = v.row(t(1)).transpose(), c = v.row(t(2)).transpose();
    normal += (b - a).cross(c - a);  // twice the area, so larger triangles weigh more
  }
  normal.normalize();
  Eigen::Vector3d tangent = (v.row(end.neighbour) - v.row(end.vertex)).transpose();
  tangent = (tangent - tangent.dot(normal) * normal).normalized();
  Eigen::Matrix3d frame;
  frame << tangent, normal.cross(tangent), normal;
  return frame;
}

size_t SurfaceBinding::coefficient_count() const {
  size_t n = 0;
  for (const auto& s : samples_) n += static_cast<size_t>(s.nonZeros());
  for (const auto& w : weights_) n += static_cast<size_t>(w.size());
  return n;
}

void SurfaceBinding::evaluate(const geometry::VertexMatrix& vertices, FibreFrame& out) const {
  if (samples_.empty()) throw std::invalid_argument("SurfaceBinding::evaluate: the binding is empty");
  if (vertices.rows() != vertex_count_)
    throw std::invalid_argument("SurfaceBinding::evaluate: " + std::to_string(vertices.rows()) +
                                " vertices for a binding to a mesh of " + std::to_string(vertex_count_));
  out.fibres = fibres_;
  out.segments = segments_;
  out.points.resize(3, static_cast<Eigen::Index>(fibres_) * (segments_ + 1));
  Eigen::Matrix<double, Eigen::Dynamic, 3> contour;
  Eigen::Matrix<float, Eigen::Dynamic, 3> mapped;
  for (int k = 0; k <= segments_; ++k) {
    contour.noalias() = samples_[static_cast<size_t>(k)] * vertices;
    // A coefficient-wise product (a blocked GEMM would repack the constant weights every
    // frame), in single precision about the section's first sample so that the rounding is
    // relative to the section's size, not to the distance from the origin (the weights sum to 1).
    const Eigen::RowVector3d centre = contour.row(0);
    mapped.noalias() = weights_[static_cast<size_t>(k)].lazyProduct((contour.rowwise() - centre).cast<float>());
    for (int f = 0; f < fibres_; ++f) out.point(f, k) = (mapped.row(f).cast<double>() + centre).transpose();
  }
  for (int f = 0; f < fibres_; ++f) {
    const auto& o = origin_ends_[static_cast<size_t>(f)];
    const auto& i = insertion_ends_[static_cast<size_t>(f)];
    out.point(f, 0) = vertices.row(o.vertex).transpose() + vertex_frame(vertices, o) * o.offset;
    out.point(f, segments_) = vertices.row(i.vertex).transpose() + vertex_frame(vertices, i) * i.offset;
  }
  for (const auto& a : anchors_) {
    const Eigen::Vector3d p0 = vertices.row(a.triangle(0)).transpose(), p1 = vertices.row(a.triangle(1)).transpose(),
                          p2 = vertices.row(a.triangle(2)).transpose();
    const Eigen::Vector3d inward = -(p1 - p0).cross(p2 - p0).normalized();
    out.points.col(a.column) = a.barycentric(0) * p0 + a.barycentric(1) * p1 + a.barycentric(2) * p2 + a.depth * inward;
  }
  for (const auto& kept : smoothing_kept_) replay_smoothing(out, kept);
  measure_lengths(out);
}

void replay_smoothing(FibreFrame& frame, const std::vector<char>& kept) {
  const int m = frame.segments;
  Eigen::Matrix3Xd q(3, m + 1);
  for (int f = 0; f < frame.fibres; ++f) {
    for (int k = 0; k <= m; ++k) q.col(k) = frame.point(f, k);
    for (int k = 2; k + 2 <= m; ++k)
      if (kept[static_cast<size_t>(f) * static_cast<size_t>(m + 1) + static_cast<size_t>(k)] == 0)
        frame.point(f, k) = 0.25 * q.col(k - 1) + 0.5 * q.col(k) + 0.25 * q.col(k + 1);
  }
}

}  // namespace msk::fibres
