#include <geometry/closest_point.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace msk::geometry {

ClosestPoint closest_point(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  if (!p.allFinite()) throw std::invalid_argument("closest_point: the query point is not finite");
  mesh.check();
  ClosestPoint best{.point = Eigen::Vector3d::Zero(), .triangle = -1, .distance = 0};
  double best2 = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < mesh.triangle_count(); ++f) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(f, 0)).transpose(),
                          b = mesh.vertices.row(mesh.triangles(f, 1)).transpose(),
                          c = mesh.vertices.row(mesh.triangles(f, 2)).transpose();
    if (!((b - a).cross(c - a).squaredNorm() > 0)) continue;
    const TriangleNearest q = nearest_on_triangle(p, a, b, c);
    if (const double d2 = (q.point - p).squaredNorm(); d2 < best2) best2 = d2, best.point = q.point, best.triangle = f;
  }
  if (best.triangle < 0) throw std::invalid_argument("closest_point: the mesh has no triangle of positive area");
  best.distance = std::sqrt(best2);
  return best;
}

}  // namespace msk::geometry
