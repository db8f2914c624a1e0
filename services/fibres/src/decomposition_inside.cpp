// Containment of the mapped fibres: anchoring the points outside the muscle, and the smoothing
// passes that keep every point inside. Both skip the distance query for a point whose known
// clearance (the distance is 1-Lipschitz) already proves it inside.
#include "decomposition_steps.hpp"

#include "parallel.hpp"

#include <algorithm>

namespace msk::fibres::detail {
namespace {

/// The barycentric coordinates of x (in the triangle's plane) in triangle (a, b, c).
Eigen::Vector3d barycentric(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                            const Eigen::Vector3d& x) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double area2 = n.squaredNorm();
  if (!(area2 > 0)) return Eigen::Vector3d(1, 0, 0);
  const double u = (c - b).cross(x - b).dot(n) / area2, v = (a - c).cross(x - c).dot(n) / area2;
  return {u, v, 1 - u - v};
}

/// The anchor of the point in `column`, outside the muscle with nearest surface point `closest`.
SurfaceAnchor anchor(const geometry::TriangleMesh& mesh, const SurfaceDistance& distance, Eigen::Index column,
                     const geometry::ClosestPoint& closest) {
  SurfaceAnchor a{.column = column, .triangle = mesh.triangles.row(closest.triangle).transpose()};
  const Eigen::Vector3d p0 = mesh.vertices.row(a.triangle(0)).transpose(),
                        p1 = mesh.vertices.row(a.triangle(1)).transpose(),
                        p2 = mesh.vertices.row(a.triangle(2)).transpose();
  a.barycentric = barycentric(p0, p1, p2, closest.point);
  const Eigen::Vector3d inward = -(p1 - p0).cross(p2 - p0).normalized();
  for (const double depth : {1e-3, 5e-4, 2.5e-4, 1e-4})
    if (distance.signed_distance(closest.point + depth * inward).value < 0) {
      a.depth = depth;
      break;
    }
  return a;
}

/// contain() for fibres [first, last): section by section, a point within a queried
/// neighbour's clearance (this and the previous section's, of these fibres) needs no query.
std::vector<SurfaceAnchor> contain_fibres(const geometry::TriangleMesh& mesh, const FibreFrame& frame,
                                          const SurfaceDistance& distance, int first, int last,
                                          std::vector<double>& clearance) {
  struct Known {
    Eigen::Vector3d point;
    double clearance;
  };
  std::vector<SurfaceAnchor> out;
  std::vector<Known> previous, current;
  for (int k = 1; k < frame.segments; ++k, std::swap(previous, current), current.clear())
    for (int f = first; f < last; ++f) {
      const Eigen::Index column = static_cast<Eigen::Index>(f) * (frame.segments + 1) + k;
      const Eigen::Vector3d p = frame.points.col(column);
      double bound = 0;
      for (const auto* known : {&previous, &current})
        for (const auto& q : *known) bound = std::max(bound, q.clearance - (p - q.point).norm());
      if (bound > 0) {
        clearance[static_cast<size_t>(column)] = bound;
        continue;
      }
      const auto d = distance.signed_distance(p);
      if (d.value <= 0) {
        clearance[static_cast<size_t>(column)] = -d.value;
        current.push_back({p, -d.value});
        continue;
      }
      out.push_back(anchor(mesh, distance, column, d.closest));
    }
  return out;
}

}  // namespace

std::vector<SurfaceAnchor> contain(const geometry::TriangleMesh& mesh, const FibreFrame& frame,
                                   const SurfaceDistance& distance, std::vector<double>& clearance) {
  clearance.assign(static_cast<size_t>(frame.points.cols()), 0.0);
  std::vector<SurfaceAnchor> halves[2];
  in_two_halves(frame.fibres, [&](int first, int last) {
    halves[first == 0 ? 0 : 1] = contain_fibres(mesh, frame, distance, first, last, clearance);
  });
  auto out = std::move(halves[0]);
  out.insert(out.end(), halves[1].begin(), halves[1].end());
  std::sort(out.begin(), out.end(), [](const SurfaceAnchor& a, const SurfaceAnchor& b) { return a.column < b.column; });
  return out;
}

void smooth(FibreFrame& frame, int iterations, const SurfaceDistance& distance, std::vector<double> clearance,
            BindingBuilder& builder) {
  const int m = frame.segments;
  for (int it = 0; it < iterations; ++it) {
    std::vector<char> kept(static_cast<size_t>(frame.points.cols()), 0);
    // Fibres are independent within a pass: each half reads and writes only its own columns.
    in_two_halves(frame.fibres, [&](int first, int last) {
      for (int f = first; f < last; ++f)
        for (int k = 2; k + 2 <= m; ++k) {
          const auto column = static_cast<size_t>(f) * static_cast<size_t>(m + 1) + static_cast<size_t>(k);
          const Eigen::Vector3d q = frame.point(f, k);
          const Eigen::Vector3d p = 0.25 * frame.point(f, k - 1) + 0.5 * q + 0.25 * frame.point(f, k + 1);
          const double move = (p - q).norm();
          if (move < clearance[column]) {
            clearance[column] -= move;
            continue;
          }
          const double d = distance.signed_distance(p).value;
          kept[column] = d > 0;
          if (d <= 0) clearance[column] = -d;
        }
    });
    replay_smoothing(frame, kept);
    builder.add_smoothing_pass(std::move(kept));
  }
}

}  // namespace msk::fibres::detail
