#include <geometry/validation.hpp>

#include <Eigen/Geometry>

#include <cmath>

namespace msk::geometry {
namespace {

/// Neumaier's compensated sum.
class CompensatedSum {
 public:
  void add(double x) noexcept {
    const double t = sum_ + x;
    compensation_ += std::abs(sum_) >= std::abs(x) ? (sum_ - t) + x : (x - t) + sum_;
    sum_ = t;
  }
  double value() const noexcept { return sum_ + compensation_; }

 private:
  double sum_ = 0;
  double compensation_ = 0;
};

}  // namespace

double enclosed_volume(const TriangleMesh& mesh) noexcept {
  if (mesh.vertex_count() == 0) return 0;
  const Eigen::RowVector3d centre = 0.5 * (mesh.vertices.colwise().minCoeff() + mesh.vertices.colwise().maxCoeff());
  CompensatedSum six_volume;
  for (Eigen::Index i = 0; i < mesh.triangle_count(); ++i) {
    const Eigen::Vector3d a = (mesh.vertices.row(mesh.triangles(i, 0)) - centre).transpose();
    const Eigen::Vector3d b = (mesh.vertices.row(mesh.triangles(i, 1)) - centre).transpose();
    const Eigen::Vector3d c = (mesh.vertices.row(mesh.triangles(i, 2)) - centre).transpose();
    six_volume.add(a.dot(b.cross(c)));
  }
  return six_volume.value() / 6.0;
}

double surface_area(const TriangleMesh& mesh) noexcept {
  CompensatedSum twice_area;
  for (Eigen::Index i = 0; i < mesh.triangle_count(); ++i) {
    const Eigen::RowVector3d a = mesh.vertices.row(mesh.triangles(i, 0));
    const Eigen::Vector3d u = (mesh.vertices.row(mesh.triangles(i, 1)) - a).transpose();
    const Eigen::Vector3d w = (mesh.vertices.row(mesh.triangles(i, 2)) - a).transpose();
    twice_area.add(u.cross(w).norm());
  }
  return twice_area.value() / 2.0;
}

}  // namespace msk::geometry
