// The decomposition of the LHDL hip's four muscles at 100 fibres x 15 segments: ends on the
// attachment areas, no two fibres crossing (apart on every section and between sections) and
// >= 99.5 % of the interior fibre points inside their muscle; every template on the gluteus
// maximus.
#include <atlas/manifest.hpp>
#include <fibres/decomposition.hpp>
#include <geometry/aabb_tree.hpp>

#include <gtest/gtest.h>

#include "support/data_root.hpp"
#include "support/lhdl_model.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace {

using namespace msk;
namespace fs = std::filesystem;

double distance_to(const std::vector<model::Landmark>& area, const Eigen::Vector3d& x) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& l : area) best = std::min(best, (l.position - x).norm());
  return best;
}

/// The distance between segments [p0, p1] and [q0, q1] (clamped closest parameters).
double segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                        const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r), c = d1.dot(r), b = d1.dot(d2);
  const double denom = a * e - b * b;
  double s = denom > 1e-30 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  double t = e > 0 ? (b * s + f) / e : 0.0;
  if (t < 0 || t > 1) {
    t = std::clamp(t, 0.0, 1.0);
    s = a > 0 ? std::clamp((b * t - c) / a, 0.0, 1.0) : 0.0;
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

/// The closest approach of two different fibres' interior segments (the first and last segments
/// are left out: fibres share attachment points there by design).
double closest_approach(const fibres::FibreSet& set) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 1; k + 1 < set.segments; ++k)
    for (size_t a = 0; a < set.fibres.size(); ++a)
      for (size_t b = a + 1; b < set.fibres.size(); ++b) {
        const auto& p = set.fibres[a].points;
        const auto& q = set.fibres[b].points;
        best = std::min(best, segment_distance(p[size_t(k)], p[size_t(k) + 1], q[size_t(k)], q[size_t(k) + 1]));
      }
  return best;
}

/// Checks one decomposition and prints its figures.
void check(const model::Muscle& muscle, const fibres::FibreSet& set, const char* label) {
  const auto& mesh = test_data::lhdl_model().find_mesh(muscle.mesh_part)->mesh;
  const geometry::AabbTree tree(mesh);
  int interior = 0, inside = 0;
  double worst_end = 0, min_gap = std::numeric_limits<double>::infinity();
  for (const auto& f : set.fibres) {
    for (size_t k = 1; k + 1 < f.points.size(); ++k, ++interior)
      inside += tree.side(f.points[k]) != geometry::Side::outside;
    worst_end = std::max({worst_end, distance_to(muscle.origin_area, f.points.front()),
                          distance_to(muscle.insertion_area, f.points.back())});
  }
  for (int k = 1; k < set.segments; ++k)  // fibres apart on every interior section
    for (size_t a = 0; a < set.fibres.size(); ++a)
      for (size_t b = a + 1; b < set.fibres.size(); ++b)
        min_gap = std::min(min_gap, (set.fibres[a].points[size_t(k)] - set.fibres[b].points[size_t(k)]).norm());
  const double fraction = double(inside) / interior;
  const double approach = closest_approach(set);
  std::printf(
      "LHDL %-18s %-9s %zu x %d: %.2f %% of interior points inside, ends within %.2f mm of their areas, "
      "closest fibres %.3f mm apart (segments %.3f mm), %d multi-loop levels, %zu points anchored inside, %.1f ms\n",
      muscle.name.c_str(), label, set.fibres.size(), set.segments, 100 * fraction, 1e3 * worst_end, 1e3 * min_gap,
      1e3 * approach, set.multi_loop_levels, set.binding.anchored_points(), 1e3 * set.seconds);
  EXPECT_GE(fraction, 0.995) << muscle.name << " " << label;
  EXPECT_LE(worst_end, 0.002) << muscle.name << " " << label;
  EXPECT_GT(min_gap, 0.0) << muscle.name << " " << label;
  EXPECT_GT(approach, 0.0) << muscle.name << " " << label << ": two fibres cross";
}

TEST(DecompositionLhdl, FourMusclesAtOneHundredByFifteen) {
  for (const auto& muscle : test_data::lhdl_model().muscles) {
    const auto set = fibres::decompose(test_data::lhdl_model().find_mesh(muscle.mesh_part)->mesh, muscle.origin_area,
                                       muscle.insertion_area, {.fibres = 100, .segments = 15});
    check(muscle, set, "parallel");
  }
}

TEST(DecompositionLhdl, EveryTemplateOnTheGluteusMaximus) {
  const auto& muscle = *test_data::lhdl_model().find_muscle("gluteus_maximus_r");
  for (const auto kind : {fibres::TemplateKind::pennate, fibres::TemplateKind::curved, fibres::TemplateKind::fanned}) {
    const auto set = fibres::decompose(test_data::lhdl_model().find_mesh(muscle.mesh_part)->mesh, muscle.origin_area,
                                       muscle.insertion_area, {.fibres = 100, .segments = 15, .kind = kind});
    check(muscle, set, fibres::to_string(kind));
  }
}

}  // namespace
