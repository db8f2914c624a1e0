#pragma once
/// \file Blemker–Delp fibre templates (seed 003, "Specification of Fiber Geometries") in the
/// unit cube [0,1]³, sliced by M+1 parallel planes z = i/M (seed 001: "evenly sliced using as
/// many parallel planes as the specified fibre points"). z runs from the origin (0) to the
/// insertion (1); (x, y) is the cross-section, later mapped onto each isoline contour with mean
/// value coordinates (fibres/mean_value.hpp).
///
/// Every fibre is one rational quadratic Bézier curve (seed 003 eq. 4) with control points P0
/// (z = 0), P1 (z = 1/2), P2 (z = 1), weights 1, w, 1 (the standard quadratic Bernstein basis
/// (1−t)², 2t(1−t), t²; seed 003 eq. 5 as printed would give 2t² for the last). Its control
/// points are interpolated linearly (seed 003 eq. 2a) between boundary curves lying on opposite
/// faces of the cube: the x coordinates between a curve on the face x = 0 and one on x = 1 by
/// the fibre's transverse parameter u, the y coordinates between y = 0 and y = 1 by v. The (u,
/// v) of the fibres are an even layout of the unit square (even_layout). The middle weight
/// follows seed 003 eq. 3, w = 1 + weight_gain · ρ(u, v) with ρ ∈ [0, 1] the normalised
/// distance from the template's straightest fibres (seed 003 uses s ∈ [0, numfibs], which would
/// tie the shape to the fibre count; here it is normalised, and the gain is an option).
///
/// The kinds (X and Y give each boundary curve's control values P0, P1, P2 on one axis):
///  - parallel: X and Y from (0, 0, 0) to (1, 1, 1) — straight lines along z.
///  - pennate: X from (0, Δ/2, Δ) to (1−Δ, 1−Δ/2, 1), Δ = tan(pennation), Y as parallel:
///    straight fibres inclined by the pennation angle in the x–z plane; at the origin they cover
///    x ∈ [0, 1−Δ], at the insertion x ∈ [Δ, 1]. ρ = 1 − u (irrelevant to the straight shape).
///  - curved: X from (0, c, 0) to (1, 1, 1), c = curvature, Y as parallel: each fibre starts
///    and ends at the same (x, y) and bows towards +x, most on the x = 0 face, not at all on the
///    x = 1 face. ρ = 1 − u (the seed's heavier weight on the more curved boundary).
///  - fanned: X and Y from (0, 0, ½−f/2) to (1, 1, ½+f/2), f = fan_spread: four boundary
///    curves, one per side face (seed 003: "attachments on all four sides"); fibres leave the
///    broad origin along z (P1 above P0) and converge onto a centred square of side f at the
///    insertion. ρ = max(|2u−1|, |2v−1|): the outer fibres curve most. For a fan that is narrow
///    at the origin, swap the muscle's origin and insertion.
///
/// Control points lie in the cube and weights are positive, so every curve stays in the cube
/// (convex hull) and its z is strictly monotone in t (variation diminishing), so each plane
/// z = i/M meets each fibre exactly once. The transverse maps are monotone in u and v, so
/// fibres keep their order on every section and do not cross.
#include <Eigen/Core>

#include <array>
#include <string_view>
#include <vector>

namespace msk::fibres {

/// The four template fibre geometries of seed 003 (Fig. 4).
enum class TemplateKind { parallel, pennate, curved, fanned };

/// The lower-case name of `kind` ("parallel", "pennate", "curved", "fanned").
const char* to_string(TemplateKind kind);

/// The kind named `name` (as to_string spells it).
/// \throws std::invalid_argument naming `name` when it is not one of the four.
TemplateKind parse_template_kind(std::string_view name);

/// Shape parameters of the templates; each kind reads only its own (weight_gain: all).
struct TemplateOptions {
  double pennation_deg = 20.0;  ///< pennate: fibre angle to the z axis in the cube, (0, 40]
  double curvature = 0.5;       ///< curved: x offset of P1 on the x = 0 face, (0, 1)
  double fan_spread = 0.25;     ///< fanned: insertion width / origin width, (0, 1)
  double weight_gain = 1.0;     ///< seed 003 eq. 3: w = 1 + gain·ρ, [0, 100]
};

/// One rational quadratic Bézier curve: weights 1, `weight`, 1 on control points 0, 1, 2.
struct RationalQuadratic {
  std::array<Eigen::Vector3d, 3> control;
  double weight = 1.0;

  /// The curve's point at parameter t ∈ [0, 1] (seed 003 eq. 4).
  Eigen::Vector3d point(double t) const;

  /// The parameter t where the curve's z equals `z` (safeguarded Newton on the Bernstein
  /// numerator). Requires z0 < z1 < z2 of the control points, so z(t) is monotone.
  /// \throws std::invalid_argument when z is outside [z0, z2] or not finite, or the control z
  ///   values are not increasing, or the weight is not positive.
  double parameter_at_z(double z) const;
};

/// A template sliced by the planes z = i/M, i = 0..M: N fibres × (M+1) points.
struct TemplateSections {
  int fibres = 0;
  int segments = 0;                     ///< M; each fibre has M + 1 points
  std::vector<Eigen::Vector3d> points;  ///< fibre-major: points[k·(M+1) + i], z = i/M exactly

  /// Fibre k's point on section i.
  const Eigen::Vector3d& at(int fibre, int section) const { return points[index(fibre, section)]; }
  /// The (x, y) of every fibre on section i, in fibre order (what map_section takes).
  std::vector<Eigen::Vector2d> section(int i) const;
  /// Fibre k's M + 1 points from origin to insertion.
  std::vector<Eigen::Vector3d> fibre(int k) const;

 private:
  size_t index(int fibre, int section) const;
};

/// N (u, v) positions evenly spread over [0,1]²: rows of cell-centred points, the row count
/// chosen to maximise the smallest spacing and the points shared between rows so counts differ
/// by at most one. Row-major order: v increasing by row, u increasing within a row. The
/// smallest distance is min(1/rows, 1/longest row) (adjacent rows are 1/rows apart), close to
/// the square-grid ideal 1/√N, and no point lies on the square's boundary.
/// \throws std::invalid_argument when n is outside [1, FibreTemplate::max_fibres].
std::vector<Eigen::Vector2d> even_layout(int n);

/// N template fibres of one kind.
class FibreTemplate {
 public:
  static constexpr int max_fibres = 100000;
  static constexpr int max_segments = 10000;
  static constexpr long long max_points = 10000000;  ///< N · (M+1) cap for slice()

  /// \throws std::invalid_argument when fibres is outside [1, max_fibres] or an option of
  ///   `kind` is outside its range (TemplateOptions) or not finite.
  FibreTemplate(TemplateKind kind, int fibres, const TemplateOptions& options = {});

  TemplateKind kind() const { return kind_; }
  int fibre_count() const { return static_cast<int>(curves_.size()); }
  const TemplateOptions& options() const { return options_; }
  /// Each fibre's transverse parameters (u, v) (even_layout), in fibre order.
  const std::vector<Eigen::Vector2d>& layout() const { return layout_; }
  /// Fibre k's curve. \throws std::out_of_range for a bad k.
  const RationalQuadratic& curve(int k) const;

  /// Slices every fibre with the planes z = i/M, i = 0..M (M = segments).
  /// \throws std::invalid_argument when segments is outside [1, max_segments] or
  ///   N · (M+1) exceeds max_points.
  TemplateSections slice(int segments) const;

 private:
  TemplateKind kind_;
  TemplateOptions options_;
  std::vector<Eigen::Vector2d> layout_;
  std::vector<RationalQuadratic> curves_;
};

}  // namespace msk::fibres
