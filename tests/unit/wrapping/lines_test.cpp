// Lines of action of the phantom over a hip sweep: endpoints move with their bones, the
// iliopsoas wraps over the femoral-head sphere, lengths are continuous; malformed inputs
// give a named error for that muscle and the others keep flowing.
#include <wrapping/lines.hpp>

#include <model/joint_angles.hpp>
#include <model/kinematics.hpp>
#include <model/phantom.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using namespace msk;
constexpr double kDeg = std::numbers::pi / 180;

std::vector<model::Pose> flexed(const model::PatientModel& m, double deg) {
  return model::region_motions(m, {{"hip_flexion_r", deg * kDeg}});
}

TEST(Lines, PhantomHipSweepIsContinuousAndWrapsTheIliopsoas) {
  const auto m = model::make_phantom_model();
  wrapping::LineOfActionSolver solver(m);
  std::vector<double> last(m.muscles.size(), -1);
  int wrapped_frames = 0;
  for (int deg = -20; deg <= 90; ++deg) {
    const auto motions = flexed(m, deg);
    const auto& out = solver.solve(motions, model::coordinate_values(m, motions));
    ASSERT_EQ(out.size(), m.muscles.size());
    for (size_t k = 0; k < out.size(); ++k) {
      ASSERT_TRUE(out[k].error.empty()) << out[k].error;
      ASSERT_EQ(out[k].lines.size(), m.muscles[k].lines.size());
      const auto& line = out[k].lines.front();
      // Endpoints sit where their bones put them.
      const auto& pts = m.muscles[k].lines.front().points;
      const size_t femur = 1;
      EXPECT_LT((line.points.back() - motions[femur] * pts.back().position).norm(), 1e-12);
      EXPECT_LT((line.points.front() - motions[0] * pts.front().position).norm(), 1e-12);
      // 1° of hip motion moves an attachment some mm: the length never jumps.
      if (last[k] >= 0) {
        EXPECT_LT(std::abs(line.length - last[k]), 0.005) << m.muscles[k].name << " at " << deg;
      }
      last[k] = line.length;
      if (k == 0 && line.wrapped) ++wrapped_frames;
    }
  }
  EXPECT_GT(wrapped_frames, 10);
}

TEST(Lines, MalformedInputsNameTheMuscleAndSpareTheOthers) {
  auto m = model::make_phantom_model();
  m.muscles.front().obstacles.front().radii.setZero();  // zero-radius obstacle on the iliopsoas
  wrapping::LineOfActionSolver solver(m);
  auto motions = flexed(m, 30);
  const auto& out = solver.solve(motions, {});
  EXPECT_NE(out[0].error.find("iliopsoas_r"), std::string::npos) << out[0].error;
  EXPECT_NE(out[0].error.find("femoral_head_wrap"), std::string::npos) << out[0].error;
  for (size_t k = 1; k < out.size(); ++k) EXPECT_TRUE(out[k].error.empty()) << out[k].error;
  // A NaN pose of the femur: every muscle inserting there reports it, naming the region.
  motions[1].translation.x() = std::nan("");
  const auto& bad = solver.solve(motions, {});
  for (const auto& mu : bad) EXPECT_NE(mu.error.find("femur_r"), std::string::npos) << mu.error;
  EXPECT_THROW(solver.solve({}, {}), std::invalid_argument);
  auto broken = model::make_phantom_model();
  broken.muscles.front().lines.front().obstacles = {"nothing"};
  EXPECT_THROW(wrapping::LineOfActionSolver{broken}, std::invalid_argument);
}

}  // namespace
