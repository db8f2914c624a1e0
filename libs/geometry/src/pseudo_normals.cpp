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

/// Each side (3 · triangle + k: the edge from corner k to k + 1) paired with the other side of
/// its edge, or nothing unless every edge has exactly two sides running in opposite directions
/// (closed, no non-manifold edge, consistently oriented) and no triangle repeats an index. A
/// sort of 64-bit edge keys: linear passes otherwise.
std::optional<std::vector<uint32_t>> side_partners(const TriangleMesh& mesh) {
  const auto& t = mesh.triangles;
  std::vector<std::pair<uint64_t, uint32_t>> sides;
  sides.reserve(3 * static_cast<size_t>(t.rows()));
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    if (t(f, 0) == t(f, 1) || t(f, 1) == t(f, 2) || t(f, 0) == t(f, 2)) return std::nullopt;
    for (int k = 0; k < 3; ++k) {
      const auto [lo, hi] = std::minmax(t(f, k), t(f, (k + 1) % 3));
      sides.emplace_back((static_cast<uint64_t>(lo) << 32) | static_cast<uint32_t>(hi),
                         static_cast<uint32_t>(3 * f + k));
    }
  }
  std::sort(sides.begin(), sides.end());
  const auto forward = [&](uint32_t side) { return t(side / 3, side % 3) < t(side / 3, (side % 3 + 1) % 3); };
  std::vector<uint32_t> partner(sides.size());
  for (size_t i = 0; i < sides.size(); i += 2) {
    const bool paired = i + 1 < sides.size() && sides[i + 1].first == sides[i].first &&
                        (i + 2 == sides.size() || sides[i + 2].first != sides[i].first);
    if (!paired || forward(sides[i].second) == forward(sides[i + 1].second)) return std::nullopt;
    partner[sides[i].second] = sides[i + 1].second;
    partner[sides[i + 1].second] = sides[i].second;
  }
  return partner;
}

/// Whether every vertex's triangles form one fan: walking across the edges around the vertex
/// from one of its triangles comes back after visiting all of them (two cones touching at a
/// vertex would not).
bool single_fans(const TriangleMesh& mesh, const std::vector<uint32_t>& partner) {
  const auto& t = mesh.triangles;
  std::vector<int> corners(static_cast<size_t>(mesh.vertex_count()), 0);
  std::vector<uint32_t> first(corners.size(), 0);
  for (Eigen::Index f = 0; f < t.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (corners[static_cast<size_t>(t(f, k))]++ == 0)
        first[static_cast<size_t>(t(f, k))] = static_cast<uint32_t>(3 * f + k);
  for (size_t v = 0; v < corners.size(); ++v) {
    if (corners[v] == 0) continue;
    int visited = 0;
    uint32_t corner = first[v];
    do {
      ++visited;
      // Across the edge entering v in this triangle (from corner k + 2 to k) to the next one.
      const uint32_t across = partner[3 * (corner / 3) + (corner % 3 + 2) % 3];
      corner = across;  // that side starts at v: its corner is v's corner in the next triangle
    } while (corner != first[v] && visited <= corners[v]);
    if (visited != corners[v]) return false;
  }
  return true;
}

}  // namespace

std::optional<PseudoNormals> pseudo_normals(const TriangleMesh& mesh) {
  const auto partner = side_partners(mesh);
  if (!partner || !single_fans(mesh, *partner) || !(signed_volume(mesh) > 0)) return std::nullopt;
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
  // Edge pseudo-normal: the sum of its two faces' normals.
  for (uint32_t side = 0; side < partner->size(); ++side)
    n.edge[side / 3][side % 3] = n.face[side / 3] + n.face[(*partner)[side] / 3];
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
