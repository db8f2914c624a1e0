#include "apply.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace msk::scaling::detail {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

void move_landmarks(std::vector<model::Landmark>& points, const std::string& region, const Deformation& d) {
  for (auto& l : points) l.position = d.point(l.position, region);
}

// A wrapping obstacle keeps its shape class; its frame turns with the local map and its
// sizes stretch with it along the obstacle's own axes.
void move_obstacle(model::Obstacle& o, const Deformation& d) {
  const Vector3d c = o.placement.translation;
  const Matrix3d j = d.jacobian(c, o.region);
  const Matrix3d r = o.placement.rotation.toRotationMatrix();
  const Vector3d sx = j * r.col(0), sy = j * r.col(1), sz = j * r.col(2);
  switch (o.shape) {
    case model::ObstacleShape::sphere: {
      const double s = std::cbrt(std::abs(j.determinant()));
      o.radii *= s;
      break;
    }
    case model::ObstacleShape::cylinder:
    case model::ObstacleShape::capped_cylinder: {
      const double radial = std::sqrt(sx.norm() * sy.norm());
      o.radii.x() *= radial;
      o.radii.y() *= radial;
      o.radii.z() *= sz.norm();
      break;
    }
    case model::ObstacleShape::ellipsoid:
      o.radii = o.radii.cwiseProduct(Vector3d(sx.norm(), sy.norm(), sz.norm()));
      break;
  }
  o.placement.rotation = Eigen::Quaterniond(closest_rotation(j * r)).normalized();
  o.placement.translation = d.point(c, o.region);
}

}  // namespace

model::PatientModel apply_deformation(const model::PatientModel& atlas, const Deformation& d) {
  model::PatientModel out = atlas;
  out.revision = atlas.revision + 1;
  for (size_t m = 0; m < out.meshes.size(); ++m) out.meshes[m].mesh.vertices = d.meshes[m];
  for (auto& r : out.regions) {
    move_landmarks(r.landmarks, r.name, d);
    const Matrix3d j = d.jacobian(r.rest_pose.translation, r.name);
    r.rest_pose.rotation =
        Eigen::Quaterniond(closest_rotation(j * r.rest_pose.rotation.toRotationMatrix())).normalized();
    r.rest_pose.translation = d.point(r.rest_pose.translation, r.name);
  }
  for (auto& j : out.joints) {
    // The centre sits between two bones: the mean of where each of them carries it.
    const Vector3d c = j.centre;
    j.centre = 0.5 * (d.point(c, j.parent_region) + d.point(c, j.child_region));
    const Matrix3d turn = closest_rotation(d.jacobian(c, j.parent_region));
    for (auto& q : j.coordinates) q.axis = (turn * q.axis).normalized();
  }
  for (auto& m : out.muscles) {
    move_landmarks(m.origin_area, m.origin_region, d);
    move_landmarks(m.insertion_area, m.insertion_region, d);
    for (auto& line : m.lines)
      for (auto& p : line.points) p.position = d.point(p.position, p.region);
    for (auto& o : m.obstacles) move_obstacle(o, d);
  }
  return out;
}

}  // namespace msk::scaling::detail
