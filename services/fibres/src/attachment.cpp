// Attachment areas to muscle vertices: a sweep over the used vertices sorted by x, so each query
// point looks only at the slab |x - p.x| <= reach instead of at every vertex.
#include <fibres/attachment.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>

namespace msk::fibres {
namespace {

/// The vertices some triangle uses, sorted by their x coordinate.
std::vector<Eigen::Index> used_vertices_by_x(const geometry::TriangleMesh& mesh) {
  std::vector<char> used(static_cast<size_t>(mesh.vertex_count()), 0);
  for (Eigen::Index f = 0; f < mesh.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k) used[static_cast<size_t>(mesh.triangles(f, k))] = 1;
  std::vector<Eigen::Index> order;
  for (size_t i = 0; i < used.size(); ++i)
    if (used[i] != 0) order.push_back(static_cast<Eigen::Index>(i));
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return mesh.vertices(a, 0) < mesh.vertices(b, 0); });
  return order;
}

/// Appends to `out` the vertices within `radius` of `p`, and returns the nearest vertex. `order`
/// and `xs` are the used vertices sorted by x and their x coordinates.
Eigen::Index gather(const geometry::TriangleMesh& mesh, const std::vector<Eigen::Index>& order,
                    const std::vector<double>& xs, const Eigen::Vector3d& p, double radius,
                    std::vector<Eigen::Index>& out) {
  const auto start = static_cast<std::ptrdiff_t>(std::lower_bound(xs.begin(), xs.end(), p.x()) - xs.begin());
  const auto n = static_cast<std::ptrdiff_t>(xs.size());
  double best = std::numeric_limits<double>::infinity();
  Eigen::Index nearest = -1;
  auto visit = [&](std::ptrdiff_t k) {
    const Eigen::Index v = order[static_cast<size_t>(k)];
    const double d = (mesh.vertices.row(v).transpose() - p).norm();
    if (d <= radius) out.push_back(v);
    if (d < best) best = d, nearest = v;
  };
  // Walk outwards both ways; a side stops once its slab is beyond both the radius and the best.
  for (std::ptrdiff_t k = start; k < n && xs[static_cast<size_t>(k)] - p.x() <= std::max(radius, best); ++k) visit(k);
  for (std::ptrdiff_t k = start - 1; k >= 0 && p.x() - xs[static_cast<size_t>(k)] <= std::max(radius, best); --k)
    visit(k);
  return nearest;
}

}  // namespace

std::vector<Eigen::Index> attachment_vertices(const geometry::TriangleMesh& muscle,
                                              const std::vector<model::Landmark>& area, double radius_m) {
  muscle.check();
  if (!std::isfinite(radius_m) || radius_m < 0)
    throw std::invalid_argument("attachment_vertices: the radius must be finite and non-negative, got " +
                                std::to_string(radius_m));
  if (area.empty()) throw std::invalid_argument("attachment_vertices: the attachment area has no points");
  for (size_t a = 0; a < area.size(); ++a)
    if (!area[a].position.allFinite())
      throw std::invalid_argument("attachment_vertices: attachment area point " + std::to_string(a) + " (" +
                                  area[a].name + ") is not finite");
  const auto order = used_vertices_by_x(muscle);
  if (order.empty()) throw std::invalid_argument("attachment_vertices: the muscle mesh has no triangles");
  std::vector<double> xs(order.size());
  std::transform(order.begin(), order.end(), xs.begin(), [&](Eigen::Index v) { return muscle.vertices(v, 0); });
  std::vector<Eigen::Index> out;
  for (const auto& point : area) {
    const Eigen::Index nearest = gather(muscle, order, xs, point.position, radius_m, out);
    out.push_back(nearest);
    // The point projected onto the surface (its nearest vertex) and its disc there.
    gather(muscle, order, xs, muscle.vertices.row(nearest).transpose(), radius_m, out);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

void check_attachments_disjoint(const std::vector<Eigen::Index>& origin, const std::vector<Eigen::Index>& insertion) {
  std::vector<Eigen::Index> a = origin, b = insertion, shared;
  std::sort(a.begin(), a.end());
  a.erase(std::unique(a.begin(), a.end()), a.end());
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(shared));
  if (!shared.empty())
    throw std::invalid_argument("the origin and insertion attachment areas overlap: " + std::to_string(shared.size()) +
                                " shared vertices (first " + std::to_string(shared.front()) + ")");
}

}  // namespace msk::fibres
