// The deformation's line evaluator (private: services/wrapping/src) against the one-off
// evaluate() it stands in for per frame.
#include "deformation_internal.hpp"

#include <wrapping/deformation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace msk::wrapping::detail {
namespace {

TEST(LineEvaluator, AgreesWithEvaluate) {
  // A helix bent enough that consecutive frames turn by a visible angle, and a straight line
  // whose frames do not turn at all (slerp's linear branch).
  std::vector<Eigen::Vector3d> helix, straight;
  for (int i = 0; i < 50; ++i) {
    const double t = 0.15 * i;
    helix.emplace_back(0.04 * std::cos(t), 0.04 * std::sin(t), 0.01 * t);
    straight.emplace_back(0.0, 0.0, 0.01 * i);
  }
  for (const auto* points : {&helix, &straight}) {
    const FramedLine rest = rest_line(resample_polyline(*points, 32));
    const FramedLine now = current_line(resample_polyline(*points, 32), rest,
                                        Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())),
                                        Eigen::Quaterniond(Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitX())));
    const LineEvaluator at(now);
    for (int k = 0; k <= 1000; ++k) {
      const double u = k / 1000.0;
      Eigen::Vector3d p_once, p_many;
      Eigen::Matrix3d f_once, f_many;
      evaluate(now, u, p_once, f_once);
      at.at(u, p_many, f_many);
      EXPECT_LE((p_once - p_many).norm(), 1e-15) << "u " << u;
      EXPECT_LE((f_once - f_many).norm(), 1e-13) << "u " << u;
    }
    // Outside [0, 1] both clamp to the ends.
    for (const double u : {-0.5, 1.5}) {
      Eigen::Vector3d p_once, p_many;
      Eigen::Matrix3d f_once, f_many;
      evaluate(now, u, p_once, f_once);
      at.at(u, p_many, f_many);
      EXPECT_LE((p_once - p_many).norm(), 1e-15);
      EXPECT_LE((f_once - f_many).norm(), 1e-13);
    }
  }
}

}  // namespace
}  // namespace msk::wrapping::detail
