// Signed distance: the nearest point from geometry::TriangleBvh, and the nearest feature's
// pseudo-normal for the sign.
#include <fibres/surface_distance.hpp>

#include "surface_topology.hpp"

#include <geometry/closest_point.hpp>
#include <geometry/triangle_bvh.hpp>

#include <cmath>
#include <optional>
#include <stdexcept>

namespace msk::fibres {
namespace {

using geometry::face;
using geometry::side0;
using Index = Eigen::Index;
using Vector = Eigen::Vector3d;

/// Whether every vertex's triangles form one fan (walking from triangle to triangle around it
/// meets all of them), given the side partners of a closed surface.
bool single_fans(const std::vector<int32_t>& partner, const std::vector<int32_t>& start,
                 const std::vector<int32_t>& corners) {
  for (size_t v = 0; v + 1 < start.size(); ++v) {
    if (start[v] == start[v + 1]) continue;
    const int32_t first = corners[static_cast<size_t>(start[v])];  // 3·f + k with corner k at v
    int32_t at = first, steps = 0;
    do {
      // The side ending at v runs from corner k + 2 to corner k; across it, v starts the side.
      at = partner[static_cast<size_t>(3 * (at / 3) + (at % 3 + 2) % 3)];
      ++steps;
    } while (at != first && steps <= start[v + 1] - start[v]);
    if (steps != start[v + 1] - start[v]) return false;
  }
  return true;
}

}  // namespace

struct SurfaceDistance::Impl {
  geometry::TriangleMesh mesh;
  std::optional<geometry::TriangleBvh> bvh;  ///< the nearest points of a closed 2-manifold
  std::vector<Vector> normal;                ///< per mesh row: unit face normal (zero for left-out rows)
  std::vector<int32_t> partner;              ///< per side: the facing side
  std::vector<int32_t> start;                ///< per vertex: its corners' range in `corners`
  std::vector<int32_t> corners;              ///< 3·f + k for the corners at each vertex
  /// Answers every query on a surface that is not a closed 2-manifold.
  std::unique_ptr<geometry::AabbTree> fallback;

  Vector pseudo_normal(int32_t row, int feature) const;
};

Vector SurfaceDistance::Impl::pseudo_normal(int32_t row, int feature) const {
  if (feature == face) return normal[static_cast<size_t>(row)];
  if (feature >= side0) {
    const int32_t other = partner[static_cast<size_t>(3 * row + feature - side0)];
    return normal[static_cast<size_t>(row)] + normal[static_cast<size_t>(other / 3)];
  }
  // A corner: the angle-weighted normals of every triangle at the vertex.
  const auto v = static_cast<size_t>(mesh.triangles(row, feature));
  Vector n = Vector::Zero();
  for (int32_t i = start[v]; i < start[v + 1]; ++i) {
    const int32_t at = corners[static_cast<size_t>(i)], f = at / 3, k = at % 3;
    const Vector p = mesh.vertices.row(mesh.triangles(f, k)).transpose();
    const Vector u = mesh.vertices.row(mesh.triangles(f, (k + 1) % 3)).transpose() - p;
    const Vector w = mesh.vertices.row(mesh.triangles(f, (k + 2) % 3)).transpose() - p;
    n += std::atan2(u.cross(w).norm(), u.dot(w)) * normal[static_cast<size_t>(f)];
  }
  return n;
}

SurfaceDistance::SurfaceDistance(const geometry::TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  mesh.check();
  Impl& m = *impl_;
  m.mesh = mesh;
  const Index rows = mesh.triangle_count();
  m.normal.assign(static_cast<size_t>(rows), Vector::Zero());
  bool any = false;
  double volume = 0;
  for (Index f = 0; f < rows; ++f) {
    if (!detail::proper_triangle(mesh, f)) continue;
    const Vector a = mesh.vertices.row(mesh.triangles(f, 0)).transpose(),
                 b = mesh.vertices.row(mesh.triangles(f, 1)).transpose(),
                 c = mesh.vertices.row(mesh.triangles(f, 2)).transpose();
    const Vector n = (b - a).cross(c - a);
    volume += a.dot(b.cross(c));
    if (!(n.squaredNorm() > 0)) continue;
    m.normal[static_cast<size_t>(f)] = n.normalized();
    any = true;
  }
  if (!any) throw std::invalid_argument("SurfaceDistance: the mesh has no triangle of positive area");
  const auto topology = detail::surface_topology(mesh);
  m.partner = topology.partner;
  m.start.assign(static_cast<size_t>(mesh.vertex_count()) + 1, 0);
  for (Index f = 0; f < rows; ++f)
    for (int k = 0; k < 3; ++k) ++m.start[static_cast<size_t>(mesh.triangles(f, k)) + 1];
  for (size_t v = 1; v < m.start.size(); ++v) m.start[v] += m.start[v - 1];
  m.corners.resize(static_cast<size_t>(m.start.back()));
  std::vector<int32_t> fill(m.start.begin(), m.start.end() - 1);
  for (Index f = 0; f < rows; ++f)
    for (int k = 0; k < 3; ++k)
      m.corners[static_cast<size_t>(fill[static_cast<size_t>(mesh.triangles(f, k))]++)] =
          static_cast<int32_t>(3 * f + k);
  // A surface that is not a 2-manifold everywhere may also overlap itself, where the
  // pseudo-normal and the ray parity disagree (on the LHDL psoas they do): such a surface
  // keeps the parity's answers throughout.
  if (!topology.closed() || !(volume > 0) || !single_fans(m.partner, m.start, m.corners)) {
    m.fallback = std::make_unique<geometry::AabbTree>(mesh);
    return;
  }
  m.bvh.emplace(mesh);
}

SurfaceDistance::~SurfaceDistance() = default;
SurfaceDistance::SurfaceDistance(SurfaceDistance&&) noexcept = default;
SurfaceDistance& SurfaceDistance::operator=(SurfaceDistance&&) noexcept = default;

bool SurfaceDistance::uses_fallback() const noexcept { return impl_->fallback != nullptr; }

geometry::SignedDistance SurfaceDistance::signed_distance(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) throw std::invalid_argument("SurfaceDistance: the query point is not finite");
  const Impl& m = *impl_;
  if (m.fallback) return m.fallback->signed_distance(p);
  const auto nearest = m.bvh->nearest(p);
  geometry::SignedDistance out;
  out.closest = {.point = nearest.point, .triangle = nearest.row, .distance = nearest.distance};
  if (out.closest.distance == 0) return out;
  const bool inside = (p - nearest.point).dot(m.pseudo_normal(static_cast<int32_t>(nearest.row), nearest.feature)) < 0;
  out.value = inside ? -out.closest.distance : out.closest.distance;
  return out;
}

}  // namespace msk::fibres
