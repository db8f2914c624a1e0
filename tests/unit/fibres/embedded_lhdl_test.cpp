// The embedded mode on the LHDL hip: the four muscles deformed by the wrapping service's
// MuscleDeformer over hip_flexion.mot, their fibres re-evaluated on each deformed surface; the
// tendon-excursion moment arms from the embedded fibres are printed next to seed 001 Table 2. The fibre points stay
// inside their deformed muscle at >= 90 % in the worst frame (94-97 % measured: the binding is linear in the surface
// vertices, so a contour that bends away from its rest plane carries interior points with it
// only approximately); the moment arms have the seed's sign.
#include <atlas/manifest.hpp>
#include <fibres/decomposition.hpp>
#include <fibres/joint_sweep.hpp>
#include <fibres/moment_arm.hpp>
#include <geometry/aabb_tree.hpp>
#include <io/mot.hpp>
#include <model/kinematics.hpp>
#include <wrapping/deformation.hpp>
#include <wrapping/lines.hpp>

#include <gtest/gtest.h>

#include "support/data_root.hpp"
#include "support/lhdl_model.hpp"

#include <cstdio>
#include <filesystem>

namespace {

using namespace msk;
namespace fs = std::filesystem;
using Lines = std::vector<std::vector<Eigen::Vector3d>>;

size_t region_index(const std::string& name) {
  for (size_t i = 0; i < test_data::lhdl_model().regions.size(); ++i)
    if (test_data::lhdl_model().regions[i].name == name) return i;
  throw std::invalid_argument("no region " + name);
}

Lines polylines(const wrapping::MuscleLines& m) {
  Lines out;
  for (const auto& l : m.lines) out.push_back(l.points);
  return out;
}

TEST(EmbeddedLhdl, FibresFollowTheDeformedMusclesOverHipFlexion) {
  const auto trial = io::read_mot(test_data::data_root() / "lhdl-hip" / "kinematics" / "hip_flexion.mot");
  const auto column = trial.column_index("hip_flexion_r");
  ASSERT_TRUE(column.has_value());
  wrapping::LineOfActionSolver lines(test_data::lhdl_model());
  const auto& rest_lines = lines.solve(model::region_motions(test_data::lhdl_model(), {}), {});
  const size_t n = test_data::lhdl_model().muscles.size();
  std::vector<fibres::FibreSet> sets;
  std::vector<wrapping::MuscleDeformer> deformers;
  for (size_t i = 0; i < n; ++i) {
    const auto& muscle = test_data::lhdl_model().muscles[i];
    const auto& mesh = test_data::lhdl_model().find_mesh(muscle.mesh_part)->mesh;
    sets.push_back(fibres::decompose(mesh, muscle.origin_area, muscle.insertion_area, {.fibres = 100, .segments = 15}));
    deformers.emplace_back(mesh, polylines(rest_lines[i]), muscle.origin_area, muscle.insertion_area);
  }
  std::vector<double> angles;
  std::vector<Eigen::MatrixXd> lengths(n, Eigen::MatrixXd(trial.times_s.size(), 100));
  std::vector<double> worst_inside(n, 1.0);
  fibres::FibreFrame frame;
  const auto poses = fibres::sweep_poses(trial);
  for (size_t r = 0; r < poses.size(); ++r) {
    const auto& q = poses[r];
    angles.push_back(q.at("hip_flexion_r"));
    const auto motions = model::region_motions(test_data::lhdl_model(), q);
    const auto& current = lines.solve(motions, q);
    for (size_t i = 0; i < n; ++i) {
      const auto& muscle = test_data::lhdl_model().muscles[i];
      const auto deformed = deformers[i].deform(polylines(current[i]), motions[region_index(muscle.origin_region)],
                                                motions[region_index(muscle.insertion_region)]);
      sets[i].binding.evaluate(deformed.vertices, frame);
      geometry::TriangleMesh surface = test_data::lhdl_model().find_mesh(muscle.mesh_part)->mesh;
      surface.vertices = deformed.vertices;
      const geometry::AabbTree tree(surface);
      int inside = 0, interior = 0;
      for (int f = 0; f < frame.fibres; ++f)
        for (int k = 1; k < frame.segments; ++k, ++interior)
          inside += tree.side(frame.point(f, k)) != geometry::Side::outside;
      worst_inside[i] = std::min(worst_inside[i], double(inside) / interior);
      for (int f = 0; f < frame.fibres; ++f) lengths[i](Eigen::Index(r), f) = frame.lengths[size_t(f)];
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const auto& muscle = test_data::lhdl_model().muscles[i];
    fibres::MuscleSweep embedded{
        .muscle = muscle.name, .coordinate = "hip_flexion_r", .angles_rad = angles, .lengths_m = lengths[i]};
    embedded.moment_arms_m.resize(lengths[i].rows(), lengths[i].cols());
    for (Eigen::Index f = 0; f < lengths[i].cols(); ++f) {
      const Eigen::VectorXd l = lengths[i].col(f);
      const auto arms = fibres::moment_arms(angles, std::vector<double>(l.data(), l.data() + l.size()));
      for (size_t p = 0; p < arms.size(); ++p) embedded.moment_arms_m(Eigen::Index(p), f) = arms[p];
    }
    const auto ours = fibres::summarise(embedded);
    const auto seed = fibres::seed_table2(muscle.name, "hip_flexion");
    ASSERT_TRUE(seed.has_value());
    std::printf(
        "embedded %-18s worst frame %.2f %% of fibre points inside; flexion moment arm %5.1f / %5.1f / %5.1f (%.1f) cm"
        " | seed 001 %5.1f / %5.1f / %5.1f (%.1f)\n",
        muscle.name.c_str(), 100 * worst_inside[i], 100 * ours.min, 100 * ours.max, 100 * ours.mean, 100 * ours.sd,
        100 * seed->min, 100 * seed->max, 100 * seed->mean, 100 * seed->sd);
    EXPECT_GE(worst_inside[i], 0.90) << muscle.name;
    if (std::abs(seed->mean) >= 0.01) {
      EXPECT_GT(ours.mean * seed->mean, 0) << muscle.name << ": the embedded moment arm has the wrong sign";
    }
  }
}

}  // namespace
