#include <wrapping/surface.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace msk::wrapping {
namespace {

// Closest point on the ellipsoid x²/a² + y²/b² + z²/c² = 1 to p (surface frame), by Newton
// on the Lagrange multiplier t: x_i = p_i a_i² / (a_i² + t).
Eigen::Vector3d ellipsoid_closest(const Eigen::Vector3d& p, const Eigen::Vector3d& r) {
  const Eigen::Vector3d r2 = r.cwiseProduct(r);
  const double outside = (p.cwiseQuotient(r)).squaredNorm() - 1;
  // Start: t = 0 is the point itself; a point well inside starts from the far side.
  double t = outside >= 0 ? 0.0 : -r2.minCoeff() * 0.5;
  for (int it = 0; it < 60; ++it) {
    double f = -1, df = 0;
    for (int i = 0; i < 3; ++i) {
      const double d = r2[i] + t;
      const double q = p[i] * r[i] / d;
      f += q * q;
      df += -2 * q * q / d;
    }
    if (std::abs(f) < 1e-14 || df == 0) break;
    double next = t - f / df;
    if (next <= -r2.minCoeff()) next = 0.5 * (t - r2.minCoeff());
    t = next;
  }
  Eigen::Vector3d x;
  for (int i = 0; i < 3; ++i) x[i] = p[i] * r2[i] / (r2[i] + t);
  return x;
}

}  // namespace

WrapSurface WrapSurface::from_obstacle(const model::Obstacle& o, const model::Pose& region_motion) {
  WrapSurface s;
  switch (o.shape) {
    case model::ObstacleShape::sphere:
      s.shape = SurfaceShape::sphere;
      break;
    case model::ObstacleShape::cylinder:
      s.shape = SurfaceShape::cylinder;
      break;
    case model::ObstacleShape::capped_cylinder:
      s.shape = SurfaceShape::capped_cylinder;
      break;
    case model::ObstacleShape::ellipsoid:
      s.shape = SurfaceShape::ellipsoid;
      break;
  }
  s.frame = region_motion * o.placement;
  s.radii = o.radii;
  s.quadrant = o.quadrant;
  if (!s.frame.translation.allFinite() || !s.frame.rotation.coeffs().allFinite())
    throw std::invalid_argument("obstacle " + o.name + ": pose is not finite");
  const bool ok = [&] {
    switch (s.shape) {
      case SurfaceShape::sphere:
        return s.radii.x() > 0 && std::isfinite(s.radii.x());
      case SurfaceShape::cylinder:
        return s.radii.x() > 0 && std::isfinite(s.radii.x()) && s.radii.z() >= 0;
      case SurfaceShape::capped_cylinder:
        return s.radii.x() > 0 && s.radii.z() > 0 && s.radii.allFinite();
      case SurfaceShape::ellipsoid:
        return (s.radii.array() > 0).all() && s.radii.allFinite();
    }
    return false;
  }();
  if (!ok) throw std::invalid_argument("obstacle " + o.name + ": dimensions must be positive and finite");
  s.frame.rotation.normalize();
  return s;
}

double WrapSurface::signed_distance(const Eigen::Vector3d& lab) const {
  const Eigen::Vector3d p = frame.inverse() * lab;
  switch (shape) {
    case SurfaceShape::sphere:
      return p.norm() - radii.x();
    case SurfaceShape::cylinder:
      return std::hypot(p.x(), p.y()) - radii.x();
    case SurfaceShape::capped_cylinder: {
      const double h = radii.z();
      const Eigen::Vector3d axis_point(0, 0, std::clamp(p.z(), -h, h));
      return (p - axis_point).norm() - radii.x();
    }
    case SurfaceShape::ellipsoid: {
      const Eigen::Vector3d x = ellipsoid_closest(p, radii);
      const double d = (p - x).norm();
      return p.cwiseQuotient(radii).squaredNorm() < 1 ? -d : d;
    }
  }
  return 0;
}

Eigen::Vector3d WrapSurface::project(const Eigen::Vector3d& lab) const {
  const Eigen::Vector3d p = frame.inverse() * lab;
  Eigen::Vector3d x;
  switch (shape) {
    case SurfaceShape::sphere:
      x = p.norm() > 0 ? Eigen::Vector3d(p * (radii.x() / p.norm())) : Eigen::Vector3d(radii.x(), 0, 0);
      break;
    case SurfaceShape::cylinder: {
      const double rho = std::hypot(p.x(), p.y());
      x = rho > 0 ? Eigen::Vector3d(p.x() * radii.x() / rho, p.y() * radii.x() / rho, p.z())
                  : Eigen::Vector3d(radii.x(), 0, p.z());
      break;
    }
    case SurfaceShape::capped_cylinder: {
      const double h = radii.z();
      const Eigen::Vector3d a(0, 0, std::clamp(p.z(), -h, h));
      const Eigen::Vector3d d = p - a;
      x = d.norm() > 0 ? Eigen::Vector3d(a + d * (radii.x() / d.norm()))
                       : Eigen::Vector3d(a + Eigen::Vector3d(radii.x(), 0, 0));
      break;
    }
    case SurfaceShape::ellipsoid:
      x = ellipsoid_closest(p, radii);
      break;
  }
  return frame * x;
}

}  // namespace msk::wrapping
