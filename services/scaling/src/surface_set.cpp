#include "surface_set.hpp"

#include <limits>
#include <stdexcept>

namespace msk::scaling::detail {

using Eigen::Vector3d;

SurfaceSet::SurfaceSet(const model::PatientModel& model) : model_(model) {
  Eigen::Index n = 0;
  for (const auto& part : model.meshes) {
    offsets_.push_back(n);
    n += part.mesh.vertex_count();
  }
  rest_.resize(n, 3);
  for (size_t m = 0; m < model.meshes.size(); ++m) {
    const auto& mesh = model.meshes[m].mesh;
    rest_.middleRows(offsets_[m], mesh.vertex_count()) = mesh.vertices;
  }
  trees_.resize(model.meshes.size());
}

const geometry::AabbTree& SurfaceSet::tree(size_t m) const {
  if (!trees_[m]) trees_[m] = std::make_unique<geometry::AabbTree>(model_.meshes[m].mesh);
  return *trees_[m];
}

std::vector<int> SurfaceSet::bones_of(const std::string& region) const {
  std::vector<int> out;
  for (size_t m = 0; m < model_.meshes.size(); ++m)
    if (model_.meshes[m].kind == model::PartKind::bone && model_.meshes[m].region == region)
      out.push_back(static_cast<int>(m));
  return out;
}

namespace {

// Barycentric weights of `p` (on or near the triangle's plane) with respect to (a, b, c).
Vector3d barycentric(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d v0 = b - a, v1 = c - a, v2 = p - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
  const double den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 0)) return {1.0, 0.0, 0.0};
  const double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  return {1.0 - v - w, v, w};
}

// The point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision Detection 5.1.5).
Vector3d closest_on_triangle(const Vector3d& p, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double den = 1.0 / (va + vb + vc);
  return a + ab * (vb * den) + ac * (vc * den);
}

}  // namespace

Anchor SurfaceSet::anchor_exhaustive(const std::vector<int>& meshes, const Vector3d& p) const {
  if (meshes.empty()) throw std::invalid_argument("no surface to anchor a point to");
  Anchor best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int m : meshes) {
    const auto& mesh = model_.meshes[static_cast<size_t>(m)].mesh;
    for (Eigen::Index t = 0; t < mesh.triangle_count(); ++t) {
      const auto tri = mesh.triangles.row(t);
      const Vector3d a = mesh.vertices.row(tri[0]), b = mesh.vertices.row(tri[1]), c = mesh.vertices.row(tri[2]);
      const Vector3d q = closest_on_triangle(p, a, b, c);
      const double d = (p - q).squaredNorm();
      if (d >= best_d) continue;
      best_d = d;
      best.mesh = m;
      for (int k = 0; k < 3; ++k) best.vertex[static_cast<size_t>(k)] = offsets_[static_cast<size_t>(m)] + tri[k];
      best.bary = barycentric(q, a, b, c);
      best.offset = p - q;
    }
  }
  Eigen::Index k = 0;
  best.bary.maxCoeff(&k);
  best.nearest = best.vertex[static_cast<size_t>(k)];
  return best;
}

Anchor SurfaceSet::anchor_to_mesh(int m, const Vector3d& p) const {
  const auto& mesh = model_.meshes[static_cast<size_t>(m)].mesh;
  const auto cp = tree(static_cast<size_t>(m)).closest_point(p);
  Anchor a{.mesh = m};
  const auto tri = mesh.triangles.row(cp.triangle);
  for (int k = 0; k < 3; ++k) a.vertex[static_cast<size_t>(k)] = offsets_[static_cast<size_t>(m)] + tri[k];
  a.bary = barycentric(cp.point, mesh.vertices.row(tri[0]).transpose(), mesh.vertices.row(tri[1]).transpose(),
                       mesh.vertices.row(tri[2]).transpose());
  a.offset = p - cp.point;
  Eigen::Index best = 0;
  a.bary.maxCoeff(&best);
  a.nearest = a.vertex[static_cast<size_t>(best)];
  return a;
}

Anchor SurfaceSet::anchor_to_meshes(const std::vector<int>& meshes, const Vector3d& p) const {
  if (meshes.empty()) throw std::invalid_argument("no surface to anchor a point to");
  Anchor best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int m : meshes) {
    Anchor a = anchor_to_mesh(m, p);
    if (a.offset.norm() < best_d) {
      best_d = a.offset.norm();
      best = a;
    }
  }
  return best;
}

Vector3d SurfaceSet::surface_point(const Anchor& a, const geometry::VertexMatrix& x) const {
  Vector3d s = Vector3d::Zero();
  for (size_t k = 0; k < 3; ++k) s += a.bary[static_cast<Eigen::Index>(k)] * x.row(a.vertex[k]).transpose();
  return s;
}

}  // namespace msk::scaling::detail
