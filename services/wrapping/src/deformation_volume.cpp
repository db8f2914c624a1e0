// The enclosed volume, its gradient, the cubic V(x + λ d) and its root nearest zero.
#include "deformation_internal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace msk::wrapping::detail {
namespace {

Eigen::Vector3d row(const geometry::VertexMatrix& x, Eigen::Index i) { return x.row(i).transpose(); }

/// Neumaier-compensated sum.
struct Sum {
  double s = 0, c = 0;
  void add(double v) {
    const double t = s + v;
    c += std::abs(s) >= std::abs(v) ? (s - t) + v : (v - t) + s;
    s = t;
  }
  double value() const { return s + c; }
};

}  // namespace

double volume(const geometry::VertexMatrix& x, const geometry::TriangleMatrix& t, const Eigen::Vector3d& centre) {
  Sum v;
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    const Eigen::Vector3d a = row(x, t(f, 0)) - centre, b = row(x, t(f, 1)) - centre, c = row(x, t(f, 2)) - centre;
    v.add(a.dot(b.cross(c)));
  }
  return v.value() / 6;
}

geometry::VertexMatrix volume_gradient(const geometry::VertexMatrix& x, const geometry::TriangleMatrix& t) {
  geometry::VertexMatrix g = geometry::VertexMatrix::Zero(x.rows(), 3);
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    const Eigen::Vector3d a = row(x, t(f, 0)), b = row(x, t(f, 1)), c = row(x, t(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a) / 6;  // area normal / 3
    for (int k = 0; k < 3; ++k) g.row(t(f, k)) += n.transpose();
  }
  return g;
}

std::array<double, 4> volume_cubic(const geometry::VertexMatrix& x, const geometry::VertexMatrix& d,
                                   const geometry::TriangleMatrix& t) {
  const Eigen::Vector3d centre = x.colwise().mean().transpose();
  Sum c0, c1, c2, c3;
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    const Eigen::Vector3d a = row(x, t(f, 0)) - centre, b = row(x, t(f, 1)) - centre, c = row(x, t(f, 2)) - centre;
    const Eigen::Vector3d da = row(d, t(f, 0)), db = row(d, t(f, 1)), dc = row(d, t(f, 2));
    c0.add(a.dot(b.cross(c)));
    c1.add(da.dot(b.cross(c)) + a.dot(db.cross(c)) + a.dot(b.cross(dc)));
    c2.add(a.dot(db.cross(dc)) + da.dot(b.cross(dc)) + da.dot(db.cross(c)));
    c3.add(da.dot(db.cross(dc)));
  }
  return {c0.value() / 6, c1.value() / 6, c2.value() / 6, c3.value() / 6};
}

double cubic_root_nearest_zero(const std::array<double, 4>& c) {
  // Closed forms (Cardano / trigonometric, or the quadratic when the cubic term vanishes) on
  // coefficients scaled to a largest non-constant one of 1, each real root Newton-polished.
  const auto p = [&](double l) { return c[0] + l * (c[1] + l * (c[2] + l * c[3])); };
  const auto dp = [&](double l) { return c[1] + l * (2 * c[2] + l * 3 * c[3]); };
  std::vector<double> roots;
  const double scale = std::max({std::abs(c[1]), std::abs(c[2]), std::abs(c[3])});
  if (!(scale > 0)) return c[0] == 0 ? 0.0 : std::numeric_limits<double>::quiet_NaN();
  const double a3 = c[3] / scale, a2 = c[2] / scale, a1 = c[1] / scale, a0 = c[0] / scale;
  if (std::abs(a3) < 1e-14) {
    if (std::abs(a2) < 1e-14) {
      roots.push_back(-a0 / a1);
    } else {
      const double disc = a1 * a1 - 4 * a2 * a0;
      if (disc >= 0) {
        const double q = -0.5 * (a1 + std::copysign(std::sqrt(disc), a1));
        roots.push_back(q / a2);
        if (q != 0) roots.push_back(a0 / q);
      }
    }
  } else {
    // Monic x³ + b x² + c x + d; Cardano / trigonometric.
    const double b = a2 / a3, cc = a1 / a3, d = a0 / a3;
    const double q = (3 * cc - b * b) / 9, r = (9 * b * cc - 27 * d - 2 * b * b * b) / 54;
    const double disc = q * q * q + r * r;
    if (disc > 0) {
      const double s = std::cbrt(r + std::sqrt(disc)), t = std::cbrt(r - std::sqrt(disc));
      roots.push_back(s + t - b / 3);
    } else {
      const double theta = q < 0 ? std::acos(std::clamp(r / std::sqrt(-q * q * q), -1.0, 1.0)) : 0.0;
      const double m = 2 * std::sqrt(std::max(-q, 0.0));
      for (int k = 0; k < 3; ++k) roots.push_back(m * std::cos((theta + 2 * k * std::numbers::pi) / 3) - b / 3);
    }
  }
  double best = std::numeric_limits<double>::quiet_NaN();
  for (double l : roots) {
    for (int it = 0; it < 4; ++it) {  // Newton polish
      const double dv = dp(l);
      if (dv == 0) break;
      l -= p(l) / dv;
    }
    if (std::isfinite(l) && (std::isnan(best) || std::abs(l) < std::abs(best))) best = l;
  }
  return best;
}

std::vector<Eigen::Vector3d> triangle_normals(const geometry::VertexMatrix& x, const geometry::TriangleMatrix& t) {
  std::vector<Eigen::Vector3d> n(static_cast<size_t>(t.rows()));
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    const Eigen::Vector3d a = row(x, t(f, 0)), b = row(x, t(f, 1)), c = row(x, t(f, 2));
    const Eigen::Vector3d m = (b - a).cross(c - a);
    const double l = m.norm();
    n[static_cast<size_t>(f)] = l > 0 ? Eigen::Vector3d(m / l) : Eigen::Vector3d::Zero();
  }
  return n;
}

}  // namespace msk::wrapping::detail
