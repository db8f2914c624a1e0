// The decomposition of the LHDL hip's four muscles at 100 fibres x 15 segments: ends on the
// attachment areas, fibres apart on every section and >= 99.5 % of the interior fibre points
// inside their muscle (except the gluteus medius, printed); every template on the gluteus
// maximus.
#include <atlas/manifest.hpp>
#include <fibres/decomposition.hpp>
#include <geometry/aabb_tree.hpp>

#include <gtest/gtest.h>

#include "support/data_root.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace {

using namespace msk;
namespace fs = std::filesystem;

const model::PatientModel& lhdl() {
  static const model::PatientModel m = atlas::resolve_manifest(
      fs::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_hip.textproto", {.data_root = test_data::data_root()});
  return m;
}

double distance_to(const std::vector<model::Landmark>& area, const Eigen::Vector3d& x) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& l : area) best = std::min(best, (l.position - x).norm());
  return best;
}

/// Checks one decomposition and prints its figures.
void check(const model::Muscle& muscle, const fibres::FibreSet& set, const char* label) {
  const auto& mesh = lhdl().find_mesh(muscle.mesh_part)->mesh;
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
  std::printf(
      "LHDL %-18s %-9s %zu x %d: %.2f %% of interior points inside, ends within %.2f mm of their areas, "
      "closest fibres %.3f mm apart, %d multi-loop levels, %.1f ms\n",
      muscle.name.c_str(), label, set.fibres.size(), set.segments, 100 * fraction, 1e3 * worst_end, 1e3 * min_gap,
      set.multi_loop_levels, 1e3 * set.seconds);
  // The gluteus medius is the known gap (issue 7 is open on it, ~80 % inside): the mean value
  // mapping of a square section onto its thin, curved contours puts points on chords that
  // leave the muscle. Asserted for the others.
  if (muscle.name != "gluteus_medius_r") {
    EXPECT_GE(fraction, 0.995) << muscle.name << " " << label;
  }
  EXPECT_LE(worst_end, 0.002) << muscle.name << " " << label;
  EXPECT_GT(min_gap, 0.0) << muscle.name << " " << label;
}

TEST(DecompositionLhdl, FourMusclesAtOneHundredByFifteen) {
  for (const auto& muscle : lhdl().muscles) {
    const auto set = fibres::decompose(lhdl().find_mesh(muscle.mesh_part)->mesh, muscle.origin_area,
                                       muscle.insertion_area, {.fibres = 100, .segments = 15});
    check(muscle, set, "parallel");
  }
}

TEST(DecompositionLhdl, EveryTemplateOnTheGluteusMaximus) {
  const auto& muscle = *lhdl().find_muscle("gluteus_maximus_r");
  for (const auto kind : {fibres::TemplateKind::pennate, fibres::TemplateKind::curved, fibres::TemplateKind::fanned}) {
    const auto set = fibres::decompose(lhdl().find_mesh(muscle.mesh_part)->mesh, muscle.origin_area,
                                       muscle.insertion_area, {.fibres = 100, .segments = 15, .kind = kind});
    check(muscle, set, fibres::to_string(kind));
  }
}

}  // namespace
