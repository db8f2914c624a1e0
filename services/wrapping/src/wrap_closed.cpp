// Sphere (closed form) and cylinder (tangent points and golden-section heights) wrapping.
#include <wrapping/wrap.hpp>

#include "wrap_internal.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace msk::wrapping {

double golden_section_minimum(const std::function<double(double)>& f, double a, double b, double tolerance,
                              int* iterations) {
  const double g = (std::sqrt(5.0) - 1) / 2;
  double c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  int n = 0;
  while (std::abs(b - a) > tolerance && n < 200) {
    if (fc < fd) {
      b = d, d = c, fd = fc, c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd, d = a + g * (b - a), fd = f(d);
    }
    ++n;
  }
  if (iterations) *iterations += n;
  return 0.5 * (a + b);
}

namespace detail {

double positive_angle(double a) {
  const double two_pi = 2 * std::numbers::pi;
  a = std::fmod(a, two_pi);
  return a < 0 ? a + two_pi : a;
}

// Which winding (+1 / -1 about `axis`, surface frame) satisfies the quadrant at the arc middle.
bool quadrant_ok(int quadrant, const Eigen::Vector3d& arc_middle_local) {
  if (quadrant == 0) return true;
  const int axis = std::abs(quadrant) - 1;
  return (quadrant > 0) == (arc_middle_local[axis] > 0);
}

}  // namespace detail

namespace {

using detail::positive_angle;

WrapPath straight(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  return {.points = {p, q}, .length = (q - p).norm()};
}

// The arc of a sphere in the plane normal to unit w: from angle a0 to a1 about w, starting
// direction e1, radius r, centre c (surface frame), mapped to the lab.
void sample_arc(const WrapSurface& s, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double r, double a0,
                double a1, int n, std::vector<Eigen::Vector3d>& out) {
  for (int k = 0; k <= n; ++k) {
    const double a = a0 + (a1 - a0) * k / n;
    out.push_back(s.frame * Eigen::Vector3d(r * (std::cos(a) * e1 + std::sin(a) * e2)));
  }
}

}  // namespace

namespace detail {

WrapPath wrap_sphere(const Eigen::Vector3d& P, const Eigen::Vector3d& Q, const WrapSurface& s, const WrapOptions& o) {
  const double r = s.radii.x();
  const Eigen::Vector3d p = s.frame.inverse() * P, q = s.frame.inverse() * Q;
  const Eigen::Vector3d d = q - p;
  const double t = d.squaredNorm() > 0 ? std::clamp(-p.dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  if ((p + t * d).norm() >= r) return straight(P, Q);
  // Short way: wind about p x q. Collinear with the centre: any plane; take the previous one.
  Eigen::Vector3d w = p.cross(q);
  const Eigen::Vector3d prev = o.previous_winding ? Eigen::Vector3d(s.frame.rotation.conjugate() * *o.previous_winding)
                                                  : Eigen::Vector3d::Zero();
  if (w.norm() < 1e-12 * p.norm() * q.norm()) {
    w = prev.norm() > 0 ? prev : p.unitOrthogonal();
    w = (w - w.dot(p.normalized()) * p.normalized()).normalized();
  } else {
    w.normalize();
  }
  auto build = [&](const Eigen::Vector3d& axis) {
    const Eigen::Vector3d e1 = p.normalized(), e2 = axis.cross(e1);
    const double aq = positive_angle(std::atan2(q.dot(e2), q.dot(e1)));
    const double ap = std::acos(r / p.norm()), bq = std::acos(r / q.norm());
    WrapPath path{.wrapped = true, .winding = s.frame.rotation * axis};
    path.points.push_back(P);
    sample_arc(s, e1, e2, r, ap, aq - bq, o.arc_samples, path.points);
    path.points.push_back(Q);
    path.length = std::sqrt(p.squaredNorm() - r * r) + std::sqrt(q.squaredNorm() - r * r) + r * (aq - ap - bq);
    const double mid = 0.5 * (ap + aq - bq);
    return std::pair{path, Eigen::Vector3d(r * (std::cos(mid) * e1 + std::sin(mid) * e2))};
  };
  auto [path, middle] = build(w);
  const bool flip_for_quadrant = !quadrant_ok(s.quadrant, middle);
  const bool flip_for_continuity = s.quadrant == 0 && prev.norm() > 0 && prev.dot(w) < 0;
  if (flip_for_quadrant || flip_for_continuity) path = build(-w).first;
  return path;
}

WrapPath wrap_cylinder(const Eigen::Vector3d& P, const Eigen::Vector3d& Q, const WrapSurface& s, const WrapOptions& o) {
  const double r = s.radii.x(), h = s.radii.z();
  const Eigen::Vector3d p = s.frame.inverse() * P, q = s.frame.inverse() * Q;
  const Eigen::Vector2d p2 = p.head<2>(), q2 = q.head<2>(), d2 = q2 - p2;
  const double t = d2.squaredNorm() > 0 ? std::clamp(-p2.dot(d2) / d2.squaredNorm(), 0.0, 1.0) : 0.0;
  if ((p2 + t * d2).norm() >= r) return straight(P, Q);
  // A finite cylinder is only an obstacle where the line crosses it within its length.
  if (h > 0 && std::abs(p.z() + t * (q.z() - p.z())) > h) return straight(P, Q);
  const double cross = p2.x() * q2.y() - p2.y() * q2.x();
  int side = cross >= 0 ? 1 : -1;
  const Eigen::Vector3d axis_lab = s.frame.rotation * Eigen::Vector3d::UnitZ();
  if (o.previous_winding && s.quadrant == 0) side = o.previous_winding->dot(axis_lab) >= 0 ? 1 : -1;
  const double ap = std::acos(r / p2.norm()), bq = std::acos(r / q2.norm());
  auto arc_for = [&](int sd, double& start, double& span) {
    start = std::atan2(p2.y(), p2.x()) + sd * ap;              // tangent point T from P
    const double exit = std::atan2(q2.y(), q2.x()) - sd * bq;  // exit point I towards Q
    span = positive_angle(sd * (exit - start));
  };
  double start = 0, span = 0;
  arc_for(side, start, span);
  if (s.quadrant != 0) {
    const double mid = start + side * 0.5 * span;
    if (!detail::quadrant_ok(s.quadrant, Eigen::Vector3d(std::cos(mid), std::sin(mid), 0)))
      side = -side, arc_for(side, start, span);
  }
  const Eigen::Vector2d t2(r * std::cos(start), r * std::sin(start));
  const double end = start + side * span;
  const Eigen::Vector2d i2(r * std::cos(end), r * std::sin(end));
  const double dp = (p2 - t2).norm(), dq = (q2 - i2).norm(), arc = r * span;
  // The seed's search: heights of the entry point T and exit point I minimising the length.
  WrapPath path{.wrapped = true, .winding = side * axis_lab};
  auto length = [&](double zt, double zi) {
    return std::hypot(dp, p.z() - zt) + std::hypot(arc, zi - zt) + std::hypot(dq, q.z() - zi);
  };
  const double lo = std::min(p.z(), q.z()), hi = std::max(p.z(), q.z());
  auto best_entry = [&](double zi) {
    return golden_section_minimum([&](double zt) { return length(zt, zi); }, lo, hi, o.tolerance_m, &path.iterations);
  };
  const double zi = golden_section_minimum([&](double z) { return length(best_entry(z), z); }, lo, hi, o.tolerance_m,
                                           &path.iterations);
  const double zt = best_entry(zi);
  path.length = length(zt, zi);
  path.points.push_back(P);
  for (int k = 0; k <= o.arc_samples; ++k) {
    const double a = start + side * span * k / o.arc_samples;
    path.points.push_back(s.frame *
                          Eigen::Vector3d(r * std::cos(a), r * std::sin(a), zt + (zi - zt) * k / o.arc_samples));
  }
  path.points.push_back(Q);
  return path;
}

}  // namespace detail

double cylinder_path_length(const Eigen::Vector3d& P, const Eigen::Vector3d& Q, const WrapSurface& s, int side) {
  const double r = s.radii.x();
  const Eigen::Vector3d p = s.frame.inverse() * P, q = s.frame.inverse() * Q;
  const Eigen::Vector2d p2 = p.head<2>(), q2 = q.head<2>();
  const double ap = std::acos(r / p2.norm()), bq = std::acos(r / q2.norm());
  const double start = std::atan2(p2.y(), p2.x()) + side * ap;
  const double exit = std::atan2(q2.y(), q2.x()) - side * bq;
  const double span = positive_angle(side * (exit - start));
  const double planar = std::sqrt(p2.squaredNorm() - r * r) + std::sqrt(q2.squaredNorm() - r * r) + r * span;
  return std::hypot(planar, q.z() - p.z());
}

}  // namespace msk::wrapping
