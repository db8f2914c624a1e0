// Lines of action for the deformation: arc-length resampling, rotation-minimising frames
// (double reflection, Wang et al. 2008) with the bones' twist, closest points.
#include "deformation_internal.hpp"

#include <wrapping/deformation.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace msk::wrapping {

std::vector<Eigen::Vector3d> resample_polyline(const std::vector<Eigen::Vector3d>& points, int n) {
  if (points.size() < 2) throw std::invalid_argument("resample_polyline: a polyline needs at least 2 points");
  if (n < 2) throw std::invalid_argument("resample_polyline: n must be at least 2, got " + std::to_string(n));
  std::vector<double> s(points.size(), 0.0);
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite())
      throw std::invalid_argument("resample_polyline: point " + std::to_string(i) + " is not finite");
    if (i > 0) s[i] = s[i - 1] + (points[i] - points[i - 1]).norm();
  }
  const double total = s.back();
  if (!(total > 0)) throw std::invalid_argument("resample_polyline: the polyline has zero length");
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<size_t>(n));
  size_t seg = 0;
  for (int k = 0; k < n; ++k) {
    if (k == 0) {
      out.push_back(points.front());
      continue;
    }
    if (k == n - 1) {
      out.push_back(points.back());
      continue;
    }
    const double target = total * k / (n - 1);
    while (seg + 2 < points.size() && s[seg + 1] < target) ++seg;
    const double len = s[seg + 1] - s[seg];
    const double t = len > 0 ? std::clamp((target - s[seg]) / len, 0.0, 1.0) : 0.0;
    out.push_back(points[seg] + t * (points[seg + 1] - points[seg]));
  }
  return out;
}

}  // namespace msk::wrapping

namespace msk::wrapping::detail {
namespace {

std::vector<Eigen::Vector3d> tangents(const std::vector<Eigen::Vector3d>& p) {
  const size_t n = p.size();
  std::vector<Eigen::Vector3d> t(n);
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = p[std::min(i + 1, n - 1)] - p[i > 0 ? i - 1 : 0];
    t[i] = d.normalized();
  }
  // A repeated point leaves a zero tangent: borrow the neighbour's.
  for (size_t i = 1; i < n; ++i)
    if (t[i].squaredNorm() == 0) t[i] = t[i - 1];
  for (size_t i = n - 1; i-- > 0;)
    if (t[i].squaredNorm() == 0) t[i] = t[i + 1];
  return t;
}

Eigen::Quaterniond frame_of(const Eigen::Vector3d& t, const Eigen::Vector3d& n) {
  Eigen::Matrix3d m;
  m.col(0) = t;
  m.col(1) = n;
  m.col(2) = t.cross(n);
  return Eigen::Quaterniond(m).normalized();
}

/// Double-reflection propagation of normal n0 along points p with tangents t.
std::vector<Eigen::Quaterniond> propagate(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& t,
                                          Eigen::Vector3d n) {
  std::vector<Eigen::Quaterniond> f(p.size());
  f[0] = frame_of(t[0], n);
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const Eigen::Vector3d v1 = p[i + 1] - p[i];
    const double c1 = v1.squaredNorm();
    if (c1 > 0) {
      const Eigen::Vector3d nl = n - (2 / c1) * v1.dot(n) * v1;
      const Eigen::Vector3d tl = t[i] - (2 / c1) * v1.dot(t[i]) * v1;
      const Eigen::Vector3d v2 = t[i + 1] - tl;
      const double c2 = v2.squaredNorm();
      n = c2 > 0 ? Eigen::Vector3d(nl - (2 / c2) * v2.dot(nl) * v2) : nl;
    }
    n = (n - n.dot(t[i + 1]) * t[i + 1]).normalized();
    f[i + 1] = frame_of(t[i + 1], n);
  }
  return f;
}

std::vector<double> fractions(const std::vector<Eigen::Vector3d>& p, double& length) {
  std::vector<double> u(p.size(), 0.0);
  for (size_t i = 1; i < p.size(); ++i) u[i] = u[i - 1] + (p[i] - p[i - 1]).norm();
  length = u.back();
  for (double& x : u) x /= length;
  return u;
}

/// n turned about the minimal rotation taking unit a onto unit b.
Eigen::Vector3d turn(const Eigen::Vector3d& n, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b) * n;
}

}  // namespace

FramedLine rest_line(const std::vector<Eigen::Vector3d>& resampled) {
  FramedLine line;
  line.points = resampled;
  line.u = fractions(resampled, line.length);
  const auto t = tangents(resampled);
  // Initial normal: the axis least aligned with the tangent, made perpendicular.
  Eigen::Index axis = 0;
  t[0].cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(axis);
  line.frames = propagate(resampled, t, (e - e.dot(t[0]) * t[0]).normalized());
  return line;
}

FramedLine current_line(const std::vector<Eigen::Vector3d>& resampled, const FramedLine& rest,
                        const Eigen::Quaterniond& origin_rotation, const Eigen::Quaterniond& insertion_rotation) {
  FramedLine line;
  line.points = resampled;
  line.u = fractions(resampled, line.length);
  const auto t = tangents(resampled);
  const Eigen::Matrix3d f0 = rest.frames.front().toRotationMatrix();
  const Eigen::Vector3d t0 = origin_rotation * Eigen::Vector3d(f0.col(0));
  const Eigen::Vector3d n0 = turn(origin_rotation * Eigen::Vector3d(f0.col(1)), t0, t[0]);
  line.frames = propagate(resampled, t, (n0 - n0.dot(t[0]) * t[0]).normalized());
  // The twist the insertion bone asks for at the end, spread along the line.
  const Eigen::Matrix3d fe = rest.frames.back().toRotationMatrix();
  const Eigen::Vector3d te = insertion_rotation * Eigen::Vector3d(fe.col(0));
  Eigen::Vector3d want = turn(insertion_rotation * Eigen::Vector3d(fe.col(1)), te, t.back());
  want = (want - want.dot(t.back()) * t.back()).normalized();
  const Eigen::Matrix3d got = line.frames.back().toRotationMatrix();
  const double twist = std::atan2(Eigen::Vector3d(got.col(1)).cross(want).dot(t.back()), got.col(1).dot(want));
  if (twist != 0)
    for (size_t i = 0; i < line.frames.size(); ++i) {
      const Eigen::Vector3d ti = line.frames[i] * Eigen::Vector3d::UnitX();
      line.frames[i] = (Eigen::AngleAxisd(twist * line.u[i], ti) * line.frames[i]).normalized();
    }
  return line;
}

namespace {

/// Where arc-length fraction u lies on the line: segment k (the last with u[k] <= u, within
/// [0, n − 2]) and the fraction t of the way along it, clamped to [0, 1].
struct Place {
  size_t k = 0;
  double t = 0;
};
Place locate(const FramedLine& line, double u) {
  // The points are nearly evenly spaced, so the segment is a step or two from u's share of
  // the count.
  const size_t last = line.u.size() - 2;
  auto k = static_cast<size_t>(std::clamp(u * static_cast<double>(last + 1), 0.0, static_cast<double>(last)));
  while (k > 0 && line.u[k] > u) --k;
  while (k < last && line.u[k + 1] <= u) ++k;
  const double du = line.u[k + 1] - line.u[k];
  return {k, du > 0 ? std::clamp((u - line.u[k]) / du, 0.0, 1.0) : 0.0};
}

}  // namespace

void evaluate(const FramedLine& line, double u, Eigen::Vector3d& position, Eigen::Matrix3d& frame) {
  const auto [k, t] = locate(line, u);
  position = line.points[k] + t * (line.points[k + 1] - line.points[k]);
  frame = line.frames[k].slerp(t, line.frames[k + 1]).toRotationMatrix();
}

LineEvaluator::LineEvaluator(const FramedLine& line) : line_(&line) {
  // The same branches as Eigen's Quaternion::slerp, so at() agrees with evaluate().
  const double one = 1 - std::numeric_limits<double>::epsilon();
  for (size_t k = 0; k + 1 < line.frames.size(); ++k) {
    const double d = line.frames[k].dot(line.frames[k + 1]);
    Segment s;
    s.sign = d < 0 ? -1 : 1;
    if (std::abs(d) < one) {
      s.theta = std::acos(std::abs(d));
      const double sin_theta = std::sin(s.theta);
      s.inv_sin = 1 / sin_theta;
      s.cot_theta = std::cos(s.theta) / sin_theta;
    }
    segments_.push_back(s);
  }
}

void LineEvaluator::at(double u, Eigen::Vector3d& position, Eigen::Matrix3d& frame) const {
  const FramedLine& line = *line_;
  const auto [k, t] = locate(line, u);
  position = line.points[k] + t * (line.points[k + 1] - line.points[k]);
  const Segment& s = segments_[k];
  double scale0 = 1 - t, scale1 = t;
  if (s.theta > 0) {
    // sin((1 − t)θ) / sin θ = cos tθ − cot θ sin tθ: one sine and cosine per call.
    const double st = std::sin(t * s.theta), ct = std::cos(t * s.theta);
    scale0 = ct - s.cot_theta * st;
    scale1 = st * s.inv_sin;
  }
  const Eigen::Quaterniond q(scale0 * line.frames[k].coeffs() + s.sign * scale1 * line.frames[k + 1].coeffs());
  frame = q.toRotationMatrix();
}

LineProjection project(const FramedLine& line, const Eigen::Vector3d& x) {
  LineProjection best{0, std::numeric_limits<double>::infinity()};
  for (size_t i = 0; i + 1 < line.points.size(); ++i) {
    const Eigen::Vector3d a = line.points[i], ab = line.points[i + 1] - a;
    const double l2 = ab.squaredNorm();
    const double s = l2 > 0 ? std::clamp((x - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
    const double d = (a + s * ab - x).norm();
    if (d < best.distance) best = {line.u[i] + s * (line.u[i + 1] - line.u[i]), d};
  }
  return best;
}

}  // namespace msk::wrapping::detail
