// Blemker–Delp fibre templates: boundary curves on the cube's faces, interpolated control
// points per fibre, slicing by the planes z = i/M (see fibres/fibre_template.hpp).
#include <fibres/fibre_template.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace msk::fibres {
namespace {

/// The control values (P0, P1, P2) of one boundary curve on one axis.
using Values = std::array<double, 3>;

/// The boundary curves of one transverse axis: on the face at 0 (`a`) and at 1 (`b`).
struct AxisCurves {
  Values a;
  Values b;
};

/// Seed 003 eq. 2a on one axis: the fibre at parameter s ∈ [0, 1] between the boundaries.
Values interpolate(const AxisCurves& c, double s) {
  Values out{};
  for (size_t i = 0; i < 3; ++i) out[i] = c.a[i] + s * (c.b[i] - c.a[i]);
  return out;
}

/// The identity boundaries: straight lines on the faces at 0 and 1.
constexpr AxisCurves straight{{0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}};

/// The boundary curves of `kind` on the x and on the y axis.
std::array<AxisCurves, 2> boundaries(TemplateKind kind, const TemplateOptions& o) {
  switch (kind) {
    case TemplateKind::parallel:
      return {straight, straight};
    case TemplateKind::pennate: {
      const double d = std::tan(o.pennation_deg * std::numbers::pi / 180.0);
      return {AxisCurves{{0.0, d / 2, d}, {1.0 - d, 1.0 - d / 2, 1.0}}, straight};
    }
    case TemplateKind::curved:
      return {AxisCurves{{0.0, o.curvature, 0.0}, {1.0, 1.0, 1.0}}, straight};
    case TemplateKind::fanned: {
      const AxisCurves fan{{0.0, 0.0, 0.5 - o.fan_spread / 2}, {1.0, 1.0, 0.5 + o.fan_spread / 2}};
      return {fan, fan};
    }
  }
  throw std::invalid_argument("FibreTemplate: unknown template kind");
}

/// ρ(u, v) ∈ [0, 1] of the weight law w = 1 + gain·ρ (seed 003 eq. 3, normalised).
double weight_share(TemplateKind kind, const Eigen::Vector2d& uv) {
  switch (kind) {
    case TemplateKind::parallel:
      return 0.0;
    case TemplateKind::pennate:
    case TemplateKind::curved:
      return 1.0 - uv.x();
    case TemplateKind::fanned:
      return std::max(std::abs(2 * uv.x() - 1), std::abs(2 * uv.y() - 1));
  }
  return 0.0;
}

/// Throws unless `value` is finite and in [lo, hi] (open at an end when the flag says so).
void check_range(const char* name, double value, double lo, double hi, bool open_lo, bool open_hi) {
  const bool ok = std::isfinite(value) && (open_lo ? value > lo : value >= lo) && (open_hi ? value < hi : value <= hi);
  if (!ok)
    throw std::invalid_argument(std::string("FibreTemplate: ") + name + " = " + std::to_string(value) + " is outside " +
                                (open_lo ? "(" : "[") + std::to_string(lo) + ", " + std::to_string(hi) +
                                (open_hi ? ")" : "]"));
}

/// Throws when an option that `kind` uses is out of range.
void validate(TemplateKind kind, const TemplateOptions& o) {
  check_range("weight_gain", o.weight_gain, 0.0, 100.0, false, false);
  if (kind == TemplateKind::pennate) check_range("pennation_deg", o.pennation_deg, 0.0, 40.0, true, false);
  if (kind == TemplateKind::curved) check_range("curvature", o.curvature, 0.0, 1.0, true, true);
  if (kind == TemplateKind::fanned) check_range("fan_spread", o.fan_spread, 0.0, 1.0, true, true);
}

/// The rows of even_layout(n): the row count whose smallest spacing is largest.
int best_rows(int n) {
  int best = 1;
  double best_gap = 0;
  const int limit = static_cast<int>(std::ceil(2 * std::sqrt(static_cast<double>(n)))) + 1;
  for (int r = 1; r <= std::min(n, limit); ++r) {
    const int longest = (n + r - 1) / r;
    const double gap = std::min(1.0 / r, 1.0 / longest);
    if (gap > best_gap + 1e-15) best = r, best_gap = gap;
  }
  return best;
}

/// The Bernstein-form numerator of z(t) − z: its sign is that of z(t) − z.
double z_numerator(const RationalQuadratic& c, double t, double z) {
  const double s = 1 - t;
  return (c.control[0].z() - z) * s * s + 2 * c.weight * (c.control[1].z() - z) * s * t +
         (c.control[2].z() - z) * t * t;
}

/// The derivative of z_numerator in t.
double z_numerator_slope(const RationalQuadratic& c, double t, double z) {
  const double a = c.control[0].z() - z, b = c.weight * (c.control[1].z() - z), d = c.control[2].z() - z;
  return 2 * ((b - a) * (1 - t) + (d - b) * t);
}

}  // namespace

const char* to_string(TemplateKind kind) {
  switch (kind) {
    case TemplateKind::parallel:
      return "parallel";
    case TemplateKind::pennate:
      return "pennate";
    case TemplateKind::curved:
      return "curved";
    case TemplateKind::fanned:
      return "fanned";
  }
  return "unknown";
}

TemplateKind parse_template_kind(std::string_view name) {
  for (auto kind : {TemplateKind::parallel, TemplateKind::pennate, TemplateKind::curved, TemplateKind::fanned})
    if (name == to_string(kind)) return kind;
  throw std::invalid_argument("unknown fibre template '" + std::string(name) +
                              "' (expected parallel, pennate, curved or fanned)");
}

Eigen::Vector3d RationalQuadratic::point(double t) const {
  const double s = 1 - t;
  const double b0 = s * s, b1 = 2 * weight * s * t, b2 = t * t;
  // The same point as (b0·c0 + b1·c1 + b2·c2) / (b0 + b1 + b2), written as c0 plus weighted
  // differences so that a coordinate the control points share comes out exactly: the sections
  // of a straight fibre are then equal bit for bit and share one set of mean value weights.
  return control[0] + (b1 * (control[1] - control[0]) + b2 * (control[2] - control[0])) / (b0 + b1 + b2);
}

double RationalQuadratic::parameter_at_z(double z) const {
  const double z0 = control[0].z(), z1 = control[1].z(), z2 = control[2].z();
  if (!(z0 < z1 && z1 < z2) || !(weight > 0) || !std::isfinite(weight))
    throw std::invalid_argument("RationalQuadratic: z of the control points must increase and the weight be positive");
  if (!std::isfinite(z) || z < z0 || z > z2)
    throw std::invalid_argument("RationalQuadratic: z = " + std::to_string(z) + " is outside the curve");
  if (z == z0) return 0.0;
  if (z == z2) return 1.0;
  double lo = 0, hi = 1, t = (z - z0) / (z2 - z0);
  for (int it = 0; it < 100; ++it) {
    const double f = z_numerator(*this, t, z);
    if (f == 0) return t;
    (f < 0 ? lo : hi) = t;
    const double slope = z_numerator_slope(*this, t, z);
    double next = slope > 0 ? t - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - t) <= 1e-15 || hi - lo <= 1e-15) return next;
    t = next;
  }
  return t;
}

std::vector<Eigen::Vector2d> TemplateSections::section(int i) const {
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<size_t>(fibres));
  for (int k = 0; k < fibres; ++k) out.push_back(at(k, i).head<2>());
  return out;
}

std::vector<Eigen::Vector3d> TemplateSections::fibre(int k) const {
  const auto first = points.begin() + static_cast<std::ptrdiff_t>(index(k, 0));
  return {first, first + segments + 1};
}

size_t TemplateSections::index(int fibre, int section) const {
  if (fibre < 0 || fibre >= fibres || section < 0 || section > segments)
    throw std::out_of_range("TemplateSections: fibre " + std::to_string(fibre) + ", section " +
                            std::to_string(section) + " out of range");
  return static_cast<size_t>(fibre) * static_cast<size_t>(segments + 1) + static_cast<size_t>(section);
}

std::vector<Eigen::Vector2d> even_layout(int n) {
  if (n < 1 || n > FibreTemplate::max_fibres)
    throw std::invalid_argument("even_layout: the fibre count " + std::to_string(n) + " is outside [1, " +
                                std::to_string(FibreTemplate::max_fibres) + "]");
  const int rows = best_rows(n);
  std::vector<Eigen::Vector2d> out;
  out.reserve(static_cast<size_t>(n));
  for (int r = 0; r < rows; ++r) {
    // Row r takes the points in [r·n/rows, (r+1)·n/rows): counts differ by at most one.
    const long long first = static_cast<long long>(r) * n / rows, last = static_cast<long long>(r + 1) * n / rows;
    const auto count = static_cast<double>(last - first);
    for (long long j = 0; j < last - first; ++j)
      out.emplace_back((static_cast<double>(j) + 0.5) / count, (r + 0.5) / rows);
  }
  return out;
}

FibreTemplate::FibreTemplate(TemplateKind kind, int fibres, const TemplateOptions& options)
    : kind_(kind), options_(options) {
  if (fibres < 1 || fibres > max_fibres)
    throw std::invalid_argument("FibreTemplate: the fibre count " + std::to_string(fibres) + " is outside [1, " +
                                std::to_string(max_fibres) + "]");
  validate(kind, options);
  layout_ = even_layout(fibres);
  const auto [x_curves, y_curves] = boundaries(kind, options);
  curves_.reserve(layout_.size());
  for (const auto& uv : layout_) {
    const Values x = interpolate(x_curves, uv.x()), y = interpolate(y_curves, uv.y());
    RationalQuadratic c;
    for (size_t i = 0; i < 3; ++i) c.control[i] = Eigen::Vector3d(x[i], y[i], 0.5 * static_cast<double>(i));
    c.weight = 1.0 + options.weight_gain * weight_share(kind, uv);
    curves_.push_back(c);
  }
}

const RationalQuadratic& FibreTemplate::curve(int k) const {
  if (k < 0 || k >= fibre_count()) throw std::out_of_range("FibreTemplate: no fibre " + std::to_string(k));
  return curves_[static_cast<size_t>(k)];
}

TemplateSections FibreTemplate::slice(int segments) const {
  if (segments < 1 || segments > max_segments)
    throw std::invalid_argument("FibreTemplate: the segment count " + std::to_string(segments) + " is outside [1, " +
                                std::to_string(max_segments) + "]");
  if (static_cast<long long>(fibre_count()) * (segments + 1) > max_points)
    throw std::invalid_argument("FibreTemplate: " + std::to_string(fibre_count()) + " fibres x " +
                                std::to_string(segments + 1) + " points exceed " + std::to_string(max_points));
  TemplateSections out;
  out.fibres = fibre_count();
  out.segments = segments;
  out.points.reserve(static_cast<size_t>(out.fibres) * static_cast<size_t>(segments + 1));
  for (const auto& c : curves_) {
    for (int i = 0; i <= segments; ++i) {
      const double z = static_cast<double>(i) / segments;
      Eigen::Vector3d p = c.point(c.parameter_at_z(z));
      p = p.cwiseMax(0.0).cwiseMin(1.0);
      p.z() = z;
      out.points.push_back(p);
    }
  }
  return out;
}

}  // namespace msk::fibres
