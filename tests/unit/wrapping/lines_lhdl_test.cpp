// Lines of action of the LHDL model over its hip flexion sweep (-10..60°, the .mot of the
// dataset): every muscle solved at every frame, path lengths continuous, the iliopsoas lines
// over the femoral-head obstacle of the atlas manifest.
#include <wrapping/lines.hpp>

#include <atlas/manifest.hpp>
#include <io/mot.hpp>
#include <model/joint_angles.hpp>
#include <model/kinematics.hpp>

#include <gtest/gtest.h>

#include "support/data_root.hpp"

#include <cmath>
#include <filesystem>

namespace {

using namespace msk;
namespace fs = std::filesystem;

using msk::test_data::data_root;

TEST(LinesLhdl, HipFlexionSweepIsContinuous) {
  const auto m = atlas::resolve_manifest(fs::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_hip.textproto", {.data_root = data_root()});
  const auto sweep = io::read_mot(data_root() / "lhdl-hip" / "kinematics" / "hip_flexion.mot");
  const auto column = sweep.column_index("hip_flexion_r");
  ASSERT_TRUE(column.has_value());
  const auto* hip = m.find_joint("hip_r");
  ASSERT_NE(hip, nullptr);
  for (const auto& mu : m.muscles)
    for (const auto& l : mu.lines) {
      double closest = 1;
      for (const auto& p : l.points) closest = std::min(closest, (p.position - hip->centre).norm());
      std::printf("%s %s: %zu points, closest to the hip centre %.1f mm, obstacles %zu\n", mu.name.c_str(),
                  l.name.c_str(), l.points.size(), closest * 1e3, l.obstacles.size());
    }
  wrapping::LineOfActionSolver solver(m);
  std::map<std::string, double> last;
  std::map<std::string, double> max_step, wrapped;
  for (Eigen::Index r = 0; r < sweep.row_count(); ++r) {
    std::map<std::string, double> q;
    for (Eigen::Index c = 0; c < sweep.column_count(); ++c) q[sweep.names[static_cast<size_t>(c)]] = sweep.values(r, c);
    const auto motions = model::region_motions(m, q);
    const auto& out = solver.solve(motions, model::coordinate_values(m, motions));
    for (const auto& mu : out) {
      ASSERT_TRUE(mu.error.empty()) << mu.error;
      for (const auto& l : mu.lines) {
        const std::string key = mu.muscle + "/" + l.name;
        if (last.count(key)) max_step[key] = std::max(max_step[key], std::abs(l.length - last[key]));
        last[key] = l.length;
        wrapped[key] += l.wrapped ? 1 : 0;
      }
    }
  }
  for (const auto& [key, step] : max_step) {
    std::printf("%s: largest length change between 2° steps %.2f mm, wrapped in %.0f frames\n", key.c_str(), step * 1e3,
                wrapped[key]);
    EXPECT_LT(step, 0.01) << key;
  }
  // The psoas line passes over the femoral head in flexion.
  EXPECT_GT(wrapped["psoas_r/psoas_r"], 0);
}

}  // namespace
