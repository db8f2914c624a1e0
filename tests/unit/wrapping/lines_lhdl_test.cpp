// Lines of action of the LHDL model over its hip flexion sweep (-10..60°, the .mot of the
// dataset): every muscle solved at every frame, path lengths continuous, the iliopsoas lines
// over the femoral-head obstacle of the atlas manifest.
#include <wrapping/lines.hpp>
#include <wrapping/moment_arms.hpp>

#include <atlas/manifest.hpp>
#include <io/mot.hpp>
#include <model/joint_angles.hpp>
#include <model/kinematics.hpp>

#include <gtest/gtest.h>

#include "support/data_root.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <tuple>

namespace {

using namespace msk;
namespace fs = std::filesystem;

using msk::test_data::data_root;

TEST(LinesLhdl, HipFlexionSweepIsContinuous) {
  const auto m =
      atlas::resolve_manifest(fs::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_hip.textproto", {.data_root = data_root()});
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

namespace {

// Every LHDL line's moment arm about hip flexion, r = −∂l/∂q by MomentArmSolver, against the
// tendon excursion over a 0.5° sweep (−(l(q+Δ) − l(q−Δ)) / 2Δ from the solved lengths), from
// −10° to 60°: they agree to a few micrometres wherever the path keeps its shape (the same
// points, on or off its obstacle) over the three steps. Where it changes shape (a wrap
// starting or ending, a conditional point switching) the length has a kink or a step the
// derivative does not see, as in OpenSim; those steps are counted and left out.
TEST(LinesLhdl, MomentArmsAgreeWithTheTendonExcursionOverTheSweep) {
  const auto m =
      atlas::resolve_manifest(fs::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_hip.textproto", {.data_root = data_root()});
  wrapping::LineOfActionSolver solver(m);
  const wrapping::MomentArmSolver arms(m);
  const auto& names = arms.coordinates();
  const auto flexion = static_cast<size_t>(std::find(names.begin(), names.end(), "hip_flexion_r") - names.begin());
  ASSERT_LT(flexion, names.size());
  const double step = 0.5 * std::numbers::pi / 180;
  struct Sample {
    double length, arm;
    std::tuple<bool, size_t, size_t> shape;  // wrapped, endpoints inside, points
  };
  std::map<std::string, std::vector<Sample>> sweep;
  for (double deg = -10.5; deg <= 60.51; deg += 0.5) {
    const auto motions = model::region_motions(m, {{"hip_flexion_r", deg * std::numbers::pi / 180}});
    const auto q = model::coordinate_values(m, motions);
    for (const auto& mu : solver.solve(motions, q)) {
      ASSERT_TRUE(mu.error.empty()) << mu.error;
      for (const auto& l : mu.lines)
        sweep[l.name].push_back({l.length,
                                 arms.moment_arms(l, motions, q)[flexion],
                                 {l.wrapped, l.endpoint_inside.size(), l.points.size()}});
    }
  }
  for (const auto& [name, s] : sweep) {
    double worst = 0, mean = 0;
    int compared = 0, changes = 0;
    for (size_t i = 1; i + 1 < s.size(); ++i) {
      if (s[i - 1].shape != s[i].shape || s[i + 1].shape != s[i].shape) {
        ++changes;
        continue;
      }
      const double excursion = -(s[i + 1].length - s[i - 1].length) / (2 * step);
      worst = std::max(worst, std::abs(s[i].arm - excursion));
      mean += s[i].arm;
      ++compared;
    }
    std::printf(
        "%s: hip flexion moment arm mean %.1f mm; largest difference from the tendon excursion %.4f mm over %d "
        "angles (%d at a change of the path's shape left out)\n",
        name.c_str(), mean / compared * 1e3, worst * 1e3, compared, changes);
    EXPECT_GT(compared, 120) << name;
    EXPECT_LT(worst, 0.02e-3) << name;
  }
}

}  // namespace
