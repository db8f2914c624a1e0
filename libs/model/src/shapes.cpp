#include <model/shapes.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace msk::model {

void orthonormal_basis(const Eigen::Vector3d& w, Eigen::Vector3d& u, Eigen::Vector3d& v) {
  const Eigen::Vector3d helper = std::abs(w.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  u = helper.cross(w).normalized();
  v = w.cross(u);
}

geometry::TriangleMesh revolution_mesh(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                                       const std::vector<ProfileRing>& rings, int segments) {
  const Eigen::Vector3d axis = end - start;
  if (axis.norm() <= 0 || rings.empty() || segments < 3)
    throw std::invalid_argument("revolution_mesh: needs start != end, at least one ring and 3 segments");
  for (size_t k = 0; k < rings.size(); ++k)
    if (!(rings[k].axial > 0 && rings[k].axial < 1 && rings[k].radius > 0) ||
        (k > 0 && rings[k].axial <= rings[k - 1].axial))
      throw std::invalid_argument("revolution_mesh: ring " + std::to_string(k) + " is out of order or degenerate");
  Eigen::Vector3d u, v;
  orthonormal_basis(axis.normalized(), u, v);
  const auto n_rings = static_cast<int>(rings.size());
  geometry::TriangleMesh mesh;
  mesh.vertices.resize(2 + n_rings * segments, 3);
  mesh.vertices.row(0) = start;
  mesh.vertices.row(1) = end;
  for (int k = 0; k < n_rings; ++k)
    for (int j = 0; j < segments; ++j) {
      const double phi = 2 * std::numbers::pi * j / segments;
      mesh.vertices.row(2 + k * segments + j) =
          start + rings[k].axial * axis + rings[k].radius * (std::cos(phi) * u + std::sin(phi) * v);
    }
  const auto ring = [&](int k, int j) { return 2 + k * segments + (j % segments); };
  mesh.triangles.resize(2 * segments * n_rings, 3);
  int t = 0;
  // Orientation: (ring tangent) x (axis) is the outward radial direction.
  for (int j = 0; j < segments; ++j) mesh.triangles.row(t++) << 0, ring(0, j + 1), ring(0, j);
  for (int k = 0; k + 1 < n_rings; ++k)
    for (int j = 0; j < segments; ++j) {
      mesh.triangles.row(t++) << ring(k, j), ring(k, j + 1), ring(k + 1, j);
      mesh.triangles.row(t++) << ring(k, j + 1), ring(k + 1, j + 1), ring(k + 1, j);
    }
  for (int j = 0; j < segments; ++j) mesh.triangles.row(t++) << 1, ring(n_rings - 1, j), ring(n_rings - 1, j + 1);
  return mesh;
}

geometry::TriangleMesh ellipsoid_mesh(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, int rings,
                                      int segments) {
  std::vector<ProfileRing> profile;
  for (int k = 1; k <= rings; ++k) {
    const double theta = std::numbers::pi * k / (rings + 1);
    profile.push_back({(1 - std::cos(theta)) / 2, std::sin(theta)});
  }
  geometry::TriangleMesh mesh = revolution_mesh(Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, 0, 1), profile, segments);
  // The unit sphere's profile is in axial fractions of its diameter (2): radii scale 1.
  for (Eigen::Index i = 0; i < mesh.vertices.rows(); ++i)
    mesh.vertices.row(i) = centre.transpose() + mesh.vertices.row(i).cwiseProduct(radii.transpose());
  return mesh;
}

geometry::TriangleMesh capsule_mesh(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, int cap_rings,
                                    int body_rings, int segments) {
  const double length = (b - a).norm();
  const double total = length + 2 * radius;
  std::vector<ProfileRing> profile;
  for (int k = 1; k <= cap_rings; ++k) {
    const double theta = std::numbers::pi / 2 * k / (cap_rings + 1);  // from the pole towards the equator
    profile.push_back({(radius - radius * std::cos(theta)) / total, radius * std::sin(theta)});
  }
  for (int k = 0; k <= body_rings; ++k) profile.push_back({(radius + length * k / body_rings) / total, radius});
  for (int k = cap_rings; k >= 1; --k) {
    const double theta = std::numbers::pi / 2 * k / (cap_rings + 1);
    profile.push_back({(radius + length + radius * std::cos(theta)) / total, radius * std::sin(theta)});
  }
  const Eigen::Vector3d w = (b - a).normalized();
  return revolution_mesh(a - radius * w, b + radius * w, profile, segments);
}

geometry::TriangleMesh spindle_mesh(const Eigen::Vector3d& origin, const Eigen::Vector3d& insertion, double max_radius,
                                    int rings, int segments) {
  std::vector<ProfileRing> profile;
  for (int k = 1; k <= rings; ++k) {
    const double s = static_cast<double>(k) / (rings + 1);
    profile.push_back({s, max_radius * std::pow(std::sin(std::numbers::pi * s), 0.75)});
  }
  return revolution_mesh(origin, insertion, profile, segments);
}

}  // namespace msk::model
