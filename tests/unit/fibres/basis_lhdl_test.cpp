// The decomposition's per-surface precomputations against the one-off forms they replace: a
// decomposition from a kept DecompositionBasis equals the one-off decompose() exactly for
// every fibre count, segment count and template; the isoline tracer gives isolines()'s loops;
// the signed distance agrees with geometry::AabbTree; MeanValueMap gives
// mean_value_coordinates()'s weights.
#include <fibres/decomposition.hpp>
#include <fibres/isolines.hpp>
#include <fibres/mean_value.hpp>
#include <fibres/surface_distance.hpp>
#include <geometry/aabb_tree.hpp>

#include <gtest/gtest.h>

#include "cylinder_phantom.hpp"
#include "support/lhdl_model.hpp"

#include <random>
#include <stdexcept>

namespace {

using namespace msk;

constexpr double kRadius = 0.02, kLength = 0.2;

void expect_same(const fibres::FibreSet& a, const fibres::FibreSet& b) {
  ASSERT_EQ(a.fibres.size(), b.fibres.size());
  EXPECT_EQ(a.segments, b.segments);
  EXPECT_EQ(a.origin_vertices, b.origin_vertices);
  EXPECT_EQ(a.insertion_vertices, b.insertion_vertices);
  EXPECT_EQ(a.multi_loop_levels, b.multi_loop_levels);
  EXPECT_EQ(a.binding.anchored_points(), b.binding.anchored_points());
  EXPECT_EQ(a.binding.coefficient_count(), b.binding.coefficient_count());
  for (size_t f = 0; f < a.fibres.size(); ++f) {
    EXPECT_EQ(a.fibres[f].length_m, b.fibres[f].length_m) << "fibre " << f;
    ASSERT_EQ(a.fibres[f].points.size(), b.fibres[f].points.size());
    for (size_t k = 0; k < a.fibres[f].points.size(); ++k)
      EXPECT_EQ(a.fibres[f].points[k], b.fibres[f].points[k]) << "fibre " << f << " point " << k;
  }
}

TEST(DecompositionBasis, KeptBasisGivesTheOneOffDecompositionExactly) {
  const auto& model = test_data::lhdl_model();
  const auto& muscle = *model.find_muscle("gluteus_maximus_r");
  const auto& mesh = model.find_mesh(muscle.mesh_part)->mesh;
  const fibres::DecompositionBasis basis(mesh, muscle.origin_area, muscle.insertion_area);
  EXPECT_TRUE(basis.built_from(mesh, muscle.origin_area, muscle.insertion_area, 0.005));
  EXPECT_FALSE(basis.built_from(mesh, muscle.origin_area, muscle.insertion_area, 0.004));
  EXPECT_FALSE(basis.built_from(mesh, muscle.insertion_area, muscle.origin_area, 0.005));
  for (const auto& options : {fibres::DecompositionOptions{.fibres = 100, .segments = 15},
                              fibres::DecompositionOptions{.fibres = 256, .segments = 50},
                              fibres::DecompositionOptions{.fibres = 37, .segments = 9,
                                                           .kind = fibres::TemplateKind::curved},
                              fibres::DecompositionOptions{.fibres = 64, .segments = 20,
                                                           .kind = fibres::TemplateKind::fanned}}) {
    SCOPED_TRACE(std::to_string(options.fibres) + " x " + std::to_string(options.segments));
    expect_same(fibres::decompose(basis, options),
                fibres::decompose(mesh, muscle.origin_area, muscle.insertion_area, options));
  }
  EXPECT_THROW(fibres::decompose(basis, {.attachment_radius_m = 0.004}), std::invalid_argument);
  EXPECT_THROW(fibres::decompose(basis, {.fibres = 0}), std::invalid_argument);
}

TEST(DecompositionBasis, TheOneOffFormKeepsTheBasisItBuilt) {
  const auto& model = test_data::lhdl_model();
  const auto& muscle = *model.find_muscle("iliacus_r");
  const auto& mesh = model.find_mesh(muscle.mesh_part)->mesh;
  std::shared_ptr<const fibres::DecompositionBasis> kept;
  const fibres::DecompositionOptions options{.fibres = 100, .segments = 15};
  const auto first = fibres::decompose(mesh, muscle.origin_area, muscle.insertion_area, options, kept);
  ASSERT_NE(kept, nullptr);
  EXPECT_TRUE(kept->built_from(mesh, muscle.origin_area, muscle.insertion_area, options.attachment_radius_m));
  expect_same(first, fibres::decompose(mesh, muscle.origin_area, muscle.insertion_area, options));
  expect_same(fibres::decompose(*kept, options), first);
  // A refused decomposition leaves what was kept.
  const auto* before = kept.get();
  EXPECT_THROW(fibres::decompose(mesh, muscle.origin_area, muscle.insertion_area, {.fibres = 0}, kept),
               std::invalid_argument);
  EXPECT_EQ(kept.get(), before);
}

TEST(IsolineTracer, AllLevelsAtOnceGiveIsolinesLoops) {
  const auto c = test_data::make_cylinder(kRadius, kLength, 24, 40, true);
  const auto& model = test_data::lhdl_model();
  const auto& muscle = *model.find_muscle("iliacus_r");
  const fibres::DecompositionBasis lhdl(model.find_mesh(muscle.mesh_part)->mesh, muscle.origin_area,
                                        muscle.insertion_area);
  const fibres::DecompositionBasis cylinder(c.mesh, test_data::cap_area(kRadius, 0),
                                            test_data::cap_area(kRadius, kLength));
  for (const auto* basis : {&cylinder, &lhdl}) {
    // Unsorted levels with a repeat and one outside the field's range.
    const std::vector<double> levels{0.5, 0.01, 0.99, 0.25, 0.5, 1.5};
    const auto all = basis->tracer().trace(basis->field(), levels);
    ASSERT_EQ(all.size(), levels.size());
    for (size_t l = 0; l < levels.size(); ++l) {
      const auto one = fibres::isolines(basis->mesh(), basis->field(), levels[l]);
      ASSERT_EQ(all[l].size(), one.size()) << "level " << levels[l];
      for (size_t i = 0; i < one.size(); ++i) {
        EXPECT_EQ(all[l][i].points, one[i].points);
        EXPECT_EQ(all[l][i].length_m, one[i].length_m);
      }
    }
    EXPECT_TRUE(all.back().empty());
    EXPECT_FALSE(all.front().empty());
  }
}

TEST(SurfaceDistance, AgreesWithTheAabbTree) {
  const auto& model = test_data::lhdl_model();
  const auto c = test_data::make_cylinder(kRadius, kLength, 24, 40, true);
  std::vector<const geometry::TriangleMesh*> meshes{&c.mesh};
  for (const auto& m : model.muscles) meshes.push_back(&model.find_mesh(m.mesh_part)->mesh);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0, 1), offset(-2e-3, 2e-3);
  for (const auto* mesh : meshes) {
    const fibres::SurfaceDistance distance(*mesh);
    const geometry::AabbTree tree(*mesh);
    const Eigen::Vector3d lo = tree.bounds().min(), span = tree.bounds().max() - lo;
    int inside = 0;
    for (int i = 0; i < 2000; ++i) {
      // Half in the bounding box, half within 2 mm of a vertex (where the sign is delicate).
      const Eigen::Vector3d p =
          i % 2 == 0 ? Eigen::Vector3d(lo + Eigen::Vector3d(unit(random), unit(random), unit(random)).cwiseProduct(span))
                     : Eigen::Vector3d(mesh->vertices.row(random() % mesh->vertex_count()).transpose() +
                                       Eigen::Vector3d(offset(random), offset(random), offset(random)));
      const auto a = distance.signed_distance(p), b = tree.signed_distance(p);
      EXPECT_NEAR(a.value, b.value, 1e-12) << "query " << i;
      EXPECT_NEAR((a.closest.point - b.closest.point).norm(), 0.0, 1e-9) << "query " << i;
      inside += a.value < 0;
    }
    EXPECT_GT(inside, 100);
  }
  EXPECT_THROW(fibres::SurfaceDistance(c.mesh).signed_distance(Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
}

TEST(MeanValueMap, GivesTheOneOffCoordinates) {
  const auto polygon = fibres::unit_square_polygon(64);
  fibres::MeanValueMap map(polygon);
  std::mt19937 random(3);
  std::uniform_real_distribution<double> unit(-0.2, 1.2);
  std::vector<double> w(map.size());
  for (int i = 0; i < 500; ++i) {
    // Inside, outside, and on the boundary (a vertex, an edge).
    const Eigen::Vector2d p = i == 0 ? polygon[5] : i == 1 ? Eigen::Vector2d(0.3, 0.0) : Eigen::Vector2d(unit(random), unit(random));
    map.coordinates(p, w.data());
    const Eigen::VectorXd expected = fibres::mean_value_coordinates(polygon, p);
    for (size_t j = 0; j < w.size(); ++j) EXPECT_EQ(w[j], expected(static_cast<Eigen::Index>(j))) << i << " " << j;
  }
  EXPECT_THROW(map.coordinates(Eigen::Vector2d(NAN, 0), w.data()), std::invalid_argument);
}

}  // namespace
