// Sphere-capped cylinder and ellipsoid: the shortest path as a taut string of points kept
// outside the surface, relaxed (each point to the middle of its neighbours, projected back
// onto the surface when it falls inside), coarse to fine. Also wrap_segment's dispatch.
#include <wrapping/wrap.hpp>

#include "wrap_internal.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace msk::wrapping {
namespace detail {
namespace {

// The smallest signed distance along p → q (dense samples, then golden section around the best).
double min_distance_along(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const WrapSurface& s) {
  const int n = 64;
  int best = 0;
  double best_d = s.signed_distance(p);
  for (int k = 1; k <= n; ++k) {
    const double d = s.signed_distance(p + (q - p) * (static_cast<double>(k) / n));
    if (d < best_d) best_d = d, best = k;
  }
  const double a = std::max(0, best - 1) / double(n), b = std::min(n, best + 1) / double(n);
  const double t = golden_section_minimum([&](double u) { return s.signed_distance(p + (q - p) * u); }, a, b, 1e-9);
  return std::min(best_d, s.signed_distance(p + (q - p) * t));
}

// Relaxes the interior points until no point moves more than `tol`; returns the sweeps.
int relax(std::vector<Eigen::Vector3d>& x, const WrapSurface& s, double tol, int max_sweeps) {
  int sweep = 0;
  for (; sweep < max_sweeps; ++sweep) {
    double moved = 0;
    for (size_t i = 1; i + 1 < x.size(); ++i) {
      Eigen::Vector3d y = 0.5 * (x[i - 1] + x[i + 1]);
      if (s.signed_distance(y) < 0) y = s.project(y);
      moved = std::max(moved, (y - x[i]).norm());
      x[i] = y;
    }
    if (moved < tol) break;
  }
  return sweep;
}

}  // namespace

WrapPath wrap_string(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const WrapSurface& s, const WrapOptions& o) {
  if (min_distance_along(p, q, s) >= 0) return {.points = {p, q}, .length = (q - p).norm()};
  // Side: away from the surface centre at the segment's closest approach; the previous
  // winding or the quadrant decides when the segment passes (nearly) through the centre.
  const Eigen::Vector3d c = s.frame.translation, d = q - p;
  const double t = std::clamp((c - p).dot(d) / d.squaredNorm(), 0.0, 1.0);
  Eigen::Vector3d out = p + t * d - c;
  out -= out.dot(d.normalized()) * d.normalized();
  if (o.previous_winding) {
    const Eigen::Vector3d side = d.cross(*o.previous_winding);
    if (side.norm() > 0 && (out.norm() < 1e-9 || out.dot(side) < 0)) out = side;
  }
  if (s.quadrant != 0) {
    const int axis = std::abs(s.quadrant) - 1;
    const Eigen::Vector3d want = s.frame.rotation * (Eigen::Vector3d::Unit(axis) * (s.quadrant > 0 ? 1.0 : -1.0));
    if (out.dot(want) <= 0) out = want - want.dot(d.normalized()) * d.normalized();
  }
  if (out.norm() < 1e-12) out = d.unitOrthogonal();
  out.normalize();
  // Start: the segment with inside points pushed out along `out` to the surface (bisection).
  std::vector<Eigen::Vector3d> x;
  const int start_points = 8;
  const double reach = 2 * s.radii.maxCoeff() + d.norm();
  for (int k = 0; k <= start_points; ++k) {
    Eigen::Vector3d y = p + d * (static_cast<double>(k) / start_points);
    if (k > 0 && k < start_points && s.signed_distance(y) < 0) {
      double lo = 0, hi = reach;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (s.signed_distance(y + mid * out) < 0 ? lo : hi) = mid;
      }
      y += hi * out;
    }
    x.push_back(y);
  }
  WrapPath path{.wrapped = true};
  for (int level = 0; level < 4; ++level) {
    path.iterations += relax(x, s, o.tolerance_m * 100, 20000);
    if (level == 3) break;
    std::vector<Eigen::Vector3d> finer{x.front()};
    for (size_t i = 1; i < x.size(); ++i) finer.push_back(0.5 * (x[i - 1] + x[i])), finer.push_back(x[i]);
    x = std::move(finer);
  }
  for (size_t i = 1; i < x.size(); ++i) path.length += (x[i] - x[i - 1]).norm();
  const Eigen::Vector3d m = x[x.size() / 2];
  path.winding = (m - p).cross(q - m).normalized();
  path.points = std::move(x);
  return path;
}

}  // namespace detail

WrapPath wrap_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& q, const WrapSurface& s, const WrapOptions& o) {
  if (!p.allFinite() || !q.allFinite()) throw std::invalid_argument("wrap: an endpoint is not finite");
  // An endpoint inside the surface leaves no wrapped path: the segment stays straight (as
  // OpenSim does), flagged so the caller can report it.
  for (const auto* e : {&p, &q})
    if (s.signed_distance(*e) < -1e-9) return {.points = {p, q}, .length = (q - p).norm(), .endpoint_inside = true};
  switch (s.shape) {
    case SurfaceShape::sphere:
      return detail::wrap_sphere(p, q, s, o);
    case SurfaceShape::cylinder:
      return detail::wrap_cylinder(p, q, s, o);
    case SurfaceShape::capped_cylinder:
    case SurfaceShape::ellipsoid:
      return detail::wrap_string(p, q, s, o);
  }
  return {};
}

}  // namespace msk::wrapping
