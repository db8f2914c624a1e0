// Mean value coordinates for arbitrary planar polygons (Hormann & Floater 2006, with the
// vertex and edge cases of their Section 4) and the section-to-contour mapping.
#include <fibres/mean_value.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace msk::fibres {
namespace {

constexpr double relative_tolerance = 1e-12;

/// 2D cross product (twice the signed area of the triangle 0, a, b).
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

void check_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  if (polygon.size() < 3 || polygon.size() > static_cast<size_t>(max_polygon_samples))
    throw std::invalid_argument("mean_value_coordinates: the polygon has " + std::to_string(polygon.size()) +
                                " vertices (need 3 to " + std::to_string(max_polygon_samples) + ")");
  for (const auto& v : polygon)
    if (!v.allFinite()) throw std::invalid_argument("mean_value_coordinates: a polygon vertex is not finite");
  if (!p.allFinite()) throw std::invalid_argument("mean_value_coordinates: the point is not finite");
}

/// Vertex or edge case: fills `w` (n values) and returns true when p lies on the polygon's
/// boundary.
bool on_boundary(const std::vector<Eigen::Vector2d>& s, const std::vector<double>& r, double scale, double* w) {
  const size_t n = s.size();
  for (size_t i = 0; i < n; ++i) {
    if (r[i] <= relative_tolerance * scale) {
      std::fill(w, w + n, 0.0);
      w[i] = 1;
      return true;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    if (std::abs(cross(s[i], s[j])) <= relative_tolerance * r[i] * r[j] && s[i].dot(s[j]) < 0) {
      std::fill(w, w + n, 0.0);
      w[i] = r[j] / (r[i] + r[j]);
      w[j] = r[i] / (r[i] + r[j]);
      return true;
    }
  }
  return false;
}

/// Throws unless `samples` is in [lo, max_polygon_samples].
void check_samples(const char* who, int samples, int lo) {
  if (samples < lo || samples > max_polygon_samples)
    throw std::invalid_argument(std::string(who) + ": samples = " + std::to_string(samples) + " is outside [" +
                                std::to_string(lo) + ", " + std::to_string(max_polygon_samples) + "]");
}

}  // namespace

MeanValueMap::MeanValueMap(std::vector<Eigen::Vector2d> polygon) : polygon_(std::move(polygon)) {
  check_polygon(polygon_, Eigen::Vector2d::Zero());
  const size_t n = polygon_.size();
  for (auto* v : {&x_, &y_, &sx_, &sy_, &r_, &tan_half_}) v->resize(n + 1);
  for (size_t i = 0; i < n; ++i) x_[i] = polygon_[i].x(), y_[i] = polygon_[i].y();
  x_[n] = x_[0], y_[n] = y_[0];
  s_.resize(n);
}

void MeanValueMap::coordinates(const Eigen::Vector2d& p, double* w) {
  if (!p.allFinite()) throw std::invalid_argument("mean_value_coordinates: the point is not finite");
  const size_t n = polygon_.size();
  // Flat arrays with the first vertex repeated at the end, so each loop below has no modulo
  // and no branch the compiler cannot turn into a select: the loops vectorise. Every value is
  // the same IEEE operations as Eigen's norm() and dot() of the 2D vectors, so the weights are
  // those of mean_value_coordinates() bit for bit.
  const double px = p.x(), py = p.y();
  double* const sx = sx_.data();
  double* const sy = sy_.data();
  double* const r = r_.data();
  double* const th = tan_half_.data();
  for (size_t i = 0; i <= n; ++i) sx[i] = x_[i] - px, sy[i] = y_[i] - py;
  for (size_t i = 0; i <= n; ++i) r[i] = std::sqrt(sx[i] * sx[i] + sy[i] * sy[i]);
  double scale = 0;
  for (size_t i = 0; i < n; ++i) scale = std::max(scale, r[i]);
  for (size_t i = 0; i < n; ++i) s_[i] = Eigen::Vector2d(sx[i], sy[i]);
  if (on_boundary(s_, r_, scale, w)) return;
  // tan(α_i/2), α_i the signed angle at p between s_i and s_{i+1} (lengths r_i, r_{i+1}), stable
  // for all α ≠ ±π: sin α / (1 + cos α) when cos α ≥ 0, (1 − cos α) / sin α otherwise (both
  // computed and one kept, so the loop has no branch).
  for (size_t i = 0; i < n; ++i) {
    const double det = sx[i] * sy[i + 1] - sy[i] * sx[i + 1], dot = sx[i] * sx[i + 1] + sy[i] * sy[i + 1];
    const double rq = r[i] * r[i + 1];
    const double acute = det / (rq + dot), obtuse = (rq - dot) / det;
    th[i + 1] = dot >= 0 ? acute : obtuse;
  }
  th[0] = th[n];
  for (size_t i = 0; i < n; ++i) w[i] = (th[i] + th[i + 1]) / r[i];
  Eigen::Map<Eigen::VectorXd> weights(w, static_cast<Eigen::Index>(n));
  const double sum = weights.sum();
  if (!std::isfinite(sum) || std::abs(sum) <= relative_tolerance * weights.cwiseAbs().sum())
    throw std::invalid_argument(
        "mean_value_coordinates: the coordinates are undefined at this point "
        "(degenerate polygon)");
  weights /= sum;
}

Eigen::VectorXd mean_value_coordinates(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p) {
  check_polygon(polygon, p);
  Eigen::VectorXd w(static_cast<Eigen::Index>(polygon.size()));
  MeanValueMap(polygon).coordinates(p, w.data());
  return w;
}

std::vector<Eigen::Vector2d> unit_square_polygon(int samples) {
  check_samples("unit_square_polygon", samples, 4);
  if (samples % 4 != 0)
    throw std::invalid_argument("unit_square_polygon: samples = " + std::to_string(samples) +
                                " is not a multiple of 4");
  const int side = samples / 4;
  const std::array<Eigen::Vector2d, 4> corner{Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1),
                                              Eigen::Vector2d(0, 1)};
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<size_t>(samples));
  for (size_t c = 0; c < 4; ++c)
    for (int j = 0; j < side; ++j)
      out.push_back(corner[c] + (corner[(c + 1) % 4] - corner[c]) * (static_cast<double>(j) / side));
  return out;
}

std::vector<Eigen::Vector3d> resample_closed(const std::vector<Eigen::Vector3d>& contour, int samples, size_t start) {
  check_samples("resample_closed", samples, 3);
  const size_t n = contour.size();
  if (n < 3) throw std::invalid_argument("resample_closed: the contour has " + std::to_string(n) + " points (need 3)");
  if (start >= n)
    throw std::invalid_argument("resample_closed: start " + std::to_string(start) + " is out of range (" +
                                std::to_string(n) + " points)");
  std::vector<double> cumulative(n + 1, 0.0);  // arc length from contour[start] along the loop
  for (size_t e = 0; e < n; ++e) {
    const auto& a = contour[(start + e) % n];
    const auto& b = contour[(start + e + 1) % n];
    if (!a.allFinite()) throw std::invalid_argument("resample_closed: a contour point is not finite");
    cumulative[e + 1] = cumulative[e] + (b - a).norm();
  }
  const double total = cumulative[n];
  if (!(total > 0)) throw std::invalid_argument("resample_closed: the contour has zero length");
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<size_t>(samples));
  size_t e = 0;
  for (int j = 0; j < samples; ++j) {
    const double target = total * j / samples;
    while (e + 1 < n && cumulative[e + 1] <= target) ++e;
    const double length = cumulative[e + 1] - cumulative[e];
    const double f = length > 0 ? (target - cumulative[e]) / length : 0.0;
    const auto& a = contour[(start + e) % n];
    const auto& b = contour[(start + e + 1) % n];
    out.push_back(a + f * (b - a));
  }
  return out;
}

std::vector<Eigen::Vector3d> map_section(const std::vector<Eigen::Vector2d>& section_points,
                                         const std::vector<Eigen::Vector3d>& contour, int samples, size_t start) {
  const auto polygon = unit_square_polygon(samples);
  const auto loop = resample_closed(contour, samples, start);
  std::vector<Eigen::Vector3d> out;
  out.reserve(section_points.size());
  for (const auto& p : section_points) {
    if (!p.allFinite()) throw std::invalid_argument("map_section: a section point is not finite");
    const Eigen::VectorXd w = mean_value_coordinates(polygon, p);
    Eigen::Vector3d q = Eigen::Vector3d::Zero();
    for (size_t j = 0; j < loop.size(); ++j) q += w[static_cast<Eigen::Index>(j)] * loop[j];
    out.push_back(q);
  }
  return out;
}

}  // namespace msk::fibres
