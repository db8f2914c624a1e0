#include "pseudo_normals.hpp"

#include "mesh_topology.hpp"

#include <geometry/validation.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace msk::geometry::detail {
namespace {

Eigen::Vector3d corner(const TriangleMesh& m, Eigen::Index row, int k) {
  return m.vertices.row(m.triangles(row, k % 3)).transpose();
}

double signed_volume(const TriangleMesh& m) {
  double v = 0;
  for (Eigen::Index f = 0; f < m.triangle_count(); ++f)
    v += corner(m, f, 0).dot(corner(m, f, 1).cross(corner(m, f, 2)));
  return v / 6;
}

}  // namespace

std::optional<PseudoNormals> pseudo_normals(const TriangleMesh& mesh) {
  MeshReport report;
  analyse_topology(mesh, report);
  if (!report.closed || !report.two_manifold || !report.consistently_oriented || !(signed_volume(mesh) > 0))
    return std::nullopt;
  const auto nf = static_cast<size_t>(mesh.triangle_count());
  PseudoNormals n;
  n.face.resize(nf);
  n.vertex.assign(static_cast<size_t>(mesh.vertex_count()), Eigen::Vector3d::Zero());
  n.edge.resize(nf);
  for (Eigen::Index f = 0; f < mesh.triangle_count(); ++f) {
    const Eigen::Vector3d a = corner(mesh, f, 0), b = corner(mesh, f, 1), c = corner(mesh, f, 2);
    const Eigen::Vector3d m = (b - a).cross(c - a);
    const double l = m.norm();
    n.face[static_cast<size_t>(f)] = l > 0 ? Eigen::Vector3d(m / l) : Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = corner(mesh, f, k), e1 = corner(mesh, f, k + 1) - p, e2 = corner(mesh, f, k + 2) - p;
      const double d = e1.norm() * e2.norm();
      const double angle = d > 0 ? std::acos(std::clamp(e1.dot(e2) / d, -1.0, 1.0)) : 0.0;
      n.vertex[static_cast<size_t>(mesh.triangles(f, k))] += angle * n.face[static_cast<size_t>(f)];
    }
  }
  // Edge pseudo-normal: the sum of its two faces' normals (a 2-manifold has exactly two). The
  // half-edges sorted by undirected edge pair up the two sides (a sort of 64-bit keys: several
  // times faster than a map from edges for the 10⁴–10⁵ edges of a muscle).
  std::vector<std::pair<uint64_t, uint32_t>> sides;  // (edge key, 3 · face + k)
  sides.reserve(3 * nf);
  for (Eigen::Index f = 0; f < mesh.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto [lo, hi] = std::minmax(mesh.triangles(f, k), mesh.triangles(f, (k + 1) % 3));
      sides.emplace_back((static_cast<uint64_t>(lo) << 32) | static_cast<uint32_t>(hi),
                         static_cast<uint32_t>(3 * f + k));
    }
  std::sort(sides.begin(), sides.end());
  for (size_t i = 0; i + 1 < sides.size(); i += 2) {
    const uint32_t a = sides[i].second, b = sides[i + 1].second;
    const Eigen::Vector3d sum = n.face[a / 3] + n.face[b / 3];
    n.edge[a / 3][a % 3] = sum;
    n.edge[b / 3][b % 3] = sum;
  }
  return n;
}

Eigen::Vector3d pseudo_normal_at(const PseudoNormals& n, const TriangleMesh& mesh, Eigen::Index row,
                                 const Eigen::Vector3d& c) {
  const Eigen::Vector3d a = corner(mesh, row, 0), b = corner(mesh, row, 1), d = corner(mesh, row, 2);
  // Barycentric coordinates of c (on the triangle): a weight near 0 puts c on the opposite edge.
  const Eigen::Vector3d m = (b - a).cross(d - a);
  const double area2 = m.squaredNorm();
  if (!(area2 > 0)) return n.face[static_cast<size_t>(row)];
  const std::array<double, 3> w = {(d - b).cross(c - b).dot(m) / area2, (a - d).cross(c - d).dot(m) / area2,
                                   (b - a).cross(c - a).dot(m) / area2};
  constexpr double kOnEdge = 1e-9;
  const std::array<bool, 3> zero = {w[0] < kOnEdge, w[1] < kOnEdge, w[2] < kOnEdge};
  const int zeros = int(zero[0]) + int(zero[1]) + int(zero[2]);
  if (zeros == 0) return n.face[static_cast<size_t>(row)];
  if (zeros == 1)  // on the edge opposite the zero-weight corner: corners (k+1, k+2) = edge k+1
    for (int k = 0; k < 3; ++k)
      if (zero[static_cast<size_t>(k)]) return n.edge[static_cast<size_t>(row)][static_cast<size_t>((k + 1) % 3)];
  for (int k = 0; k < 3; ++k)  // at the corner whose weight is not zero
    if (!zero[static_cast<size_t>(k)]) return n.vertex[static_cast<size_t>(mesh.triangles(row, k))];
  return n.face[static_cast<size_t>(row)];
}

}  // namespace msk::geometry::detail
