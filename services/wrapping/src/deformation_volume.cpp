// The enclosed volume, its gradient, the cubic V(x + λ d) and its root nearest zero.
#include "deformation_internal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace msk::wrapping::detail {
namespace {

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

/// A corner of a triangle about a centre, by value: plain arithmetic on the row-major arrays
/// compiles to far less than Eigen maps do in these loops.
struct Corner {
  double x, y, z;
};
Corner corner(const double* p, int32_t vertex, const Eigen::Vector3d& centre) {
  const double* v = p + 3 * static_cast<Eigen::Index>(vertex);
  return {v[0] - centre.x(), v[1] - centre.y(), v[2] - centre.z()};
}
Corner cross(const Corner& a, const Corner& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double dot(const Corner& a, const Corner& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Corner plus(const Corner& a, const Corner& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }

}  // namespace

double volume(const geometry::VertexMatrix& x, const geometry::TriangleMatrix& t, const Eigen::Vector3d& centre) {
  Sum v;
  const int32_t* tri = t.data();
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    const Corner a = corner(x.data(), tri[3 * f], centre), b = corner(x.data(), tri[3 * f + 1], centre),
                 c = corner(x.data(), tri[3 * f + 2], centre);
    v.add(dot(a, cross(b, c)));
  }
  return v.value() / 6;
}

double volume_and_gradient(const geometry::VertexMatrix& x, const geometry::TriangleMatrix& t,
                           const Eigen::Vector3d& centre, geometry::VertexMatrix& gradient) {
  gradient.setZero(x.rows(), 3);
  double* g = gradient.data();
  Sum v;
  const int32_t* tri = t.data();
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    const Corner a = corner(x.data(), tri[3 * f], centre), b = corner(x.data(), tri[3 * f + 1], centre),
                 c = corner(x.data(), tri[3 * f + 2], centre);
    v.add(dot(a, cross(b, c)));
    // The area normal (b − a) × (c − a); a third of its half per corner.
    const Corner n = cross({b.x - a.x, b.y - a.y, b.z - a.z}, {c.x - a.x, c.y - a.y, c.z - a.z});
    for (int k = 0; k < 3; ++k) {
      double* gk = g + 3 * static_cast<Eigen::Index>(tri[3 * f + k]);
      gk[0] += n.x / 6, gk[1] += n.y / 6, gk[2] += n.z / 6;
    }
  }
  return v.value() / 6;
}

std::array<double, 4> volume_cubic(const geometry::VertexMatrix& x, const geometry::VertexMatrix& d,
                                   const geometry::TriangleMatrix& t) {
  const Eigen::Vector3d centre = x.colwise().mean().transpose();
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  // Only c0 meets the rest volume in a difference that cancels; the others are summed plainly.
  Sum c0;
  double c1 = 0, c2 = 0, c3 = 0;
  const int32_t* tri = t.data();
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    const int32_t i = tri[3 * f], j = tri[3 * f + 1], k = tri[3 * f + 2];
    const Corner a = corner(x.data(), i, centre), b = corner(x.data(), j, centre), c = corner(x.data(), k, centre);
    const Corner da = corner(d.data(), i, zero), db = corner(d.data(), j, zero), dc = corner(d.data(), k, zero);
    const Corner bc = cross(b, c), dbdc = cross(db, dc), dbc = cross(db, c), bdc = cross(b, dc);
    c0.add(dot(a, bc));
    c1 += dot(da, bc) + dot(a, plus(dbc, bdc));
    c2 += dot(a, dbdc) + dot(da, plus(bdc, dbc));
    c3 += dot(da, dbdc);
  }
  return {c0.value() / 6, c1 / 6, c2 / 6, c3 / 6};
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
    const Eigen::Vector3d a = x.row(t(f, 0)).transpose(), b = x.row(t(f, 1)).transpose(), c = x.row(t(f, 2)).transpose();
    const Eigen::Vector3d m = (b - a).cross(c - a);
    const double l = m.norm();
    n[static_cast<size_t>(f)] = l > 0 ? Eigen::Vector3d(m / l) : Eigen::Vector3d::Zero();
  }
  return n;
}

}  // namespace msk::wrapping::detail
