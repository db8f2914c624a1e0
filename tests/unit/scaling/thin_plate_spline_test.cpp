#include <scaling/thin_plate_spline.hpp>

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/QR>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace msk::scaling {
namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

/// `n` points in a 0.3 m box away from the origin (a pelvis-sized landmark cloud).
Points random_cloud(Eigen::Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  Points p(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) p.row(i) = Eigen::RowVector3d(0.4 + u(rng), -0.2 + u(rng), 0.9 + u(rng));
  return p;
}

/// A smooth non-affine deformation (a few mm to cm) of a point.
Eigen::Vector3d bend(const Eigen::Vector3d& x) {
  return x + Eigen::Vector3d(0.05 * std::sin(8 * x.y()), 0.03 * x.x() * x.z(), 0.04 * std::cos(6 * x.x()));
}

Points apply(const Points& p, const auto& f) {
  Points q(p.rows(), 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i) q.row(i) = f(Eigen::Vector3d(p.row(i).transpose())).transpose();
  return q;
}

/// The affine map of the affine tests: rotation times scale 1.15 along x, 0.9 along z.
Eigen::Matrix3d affine_map() {
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, -0.5).normalized()).toRotationMatrix();
  return rotation * Eigen::Vector3d(1.15, 1.0, 0.9).asDiagonal();
}
const Eigen::Vector3d kShift(0.03, -0.12, 0.25);

/// The bending energy -wᵀKw (up to the kernel's constant), recovered through the public API: the
/// non-affine part at the landmarks is v = K w and the distance matrix K is invertible.
double bending(const ThinPlateSpline& tps, const Points& source) {
  const Eigen::Index n = source.rows();
  Eigen::MatrixXd k(n, n), v(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d p = source.row(i).transpose();
    for (Eigen::Index j = 0; j < n; ++j) k(i, j) = (source.row(i) - source.row(j)).norm();
    v.row(i) = (tps(p) - tps.affine() * p - tps.translation()).transpose();
  }
  return -(v.transpose() * k.colPivHouseholderQr().solve(v)).trace();
}

TEST(ThinPlateSpline, InterpolatesExactlyWithoutBendingPenalty) {
  const Points source = random_cloud(25, 1);
  const Points target = apply(source, bend);
  const ThinPlateSpline tps(source, target);
  for (Eigen::Index i = 0; i < source.rows(); ++i)
    EXPECT_LT((tps(source.row(i).transpose()) - target.row(i).transpose()).norm(), 1e-12) << "landmark " << i;
  EXPECT_LT(tps.landmark_rms(), 1e-12);
  EXPECT_GT(bending(tps, source), 0);
}

TEST(ThinPlateSpline, ReproducesAnAffineTargetEverywhere) {
  const Eigen::Matrix3d a = affine_map();
  const Points source = random_cloud(12, 2);
  const Points target = apply(source, [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return a * x + kShift; });
  for (const double lambda : {0.0, 0.01, 1.0}) {
    const ThinPlateSpline tps(source, target, lambda);
    EXPECT_LT((tps.affine() - a).norm(), 1e-12) << "lambda " << lambda;
    EXPECT_LT((tps.translation() - kShift).norm(), 1e-12) << "lambda " << lambda;
    EXPECT_LT(tps.landmark_rms(), 1e-12) << "lambda " << lambda;
    // Far from the landmarks too: the kernel weights are zero.
    for (const Eigen::Vector3d& x : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, -1, 3),
                                     Eigen::Vector3d(0.4, -0.2, 0.9), Eigen::Vector3d(source.row(3).transpose())}) {
      EXPECT_LT((tps(x) - (a * x + kShift)).norm(), 1e-11) << "lambda " << lambda << " at " << x.transpose();
      EXPECT_LT((tps.jacobian(x) - a).norm(), 1e-11) << "lambda " << lambda << " at " << x.transpose();
    }
  }
}

TEST(ThinPlateSpline, FourLandmarksGiveTheirAffineMap) {
  Points source(4, 3);
  source << 0, 0, 0, 0.1, 0, 0, 0, 0.1, 0, 0, 0, 0.1;
  const Eigen::Matrix3d a = affine_map();
  const Points target = apply(source, [&](const Eigen::Vector3d& x) -> Eigen::Vector3d { return a * x + kShift; });
  const ThinPlateSpline tps(source, target);
  EXPECT_LT((tps.affine() - a).norm(), 1e-12);
  EXPECT_LT((tps.translation() - kShift).norm(), 1e-12);
}

TEST(ThinPlateSpline, LargerLambdaTradesLandmarkFitForLessBending) {
  const Points source = random_cloud(30, 3);
  const Points target = apply(source, bend);
  double previous_rms = -1, previous_bending = std::numeric_limits<double>::infinity();
  // A dense sweep: with the kernel block of the wrong sign, K + lambda W^-1 for phi(r) = r, the
  // bending would grow with lambda here (and the system turn singular at some lambda).
  for (double lambda = 0; lambda < 100; lambda = lambda == 0 ? 1e-5 : lambda * 1.5) {
    const ThinPlateSpline tps(source, target, lambda);
    const double energy = bending(tps, source);
    EXPECT_GT(tps.landmark_rms(), previous_rms) << "lambda " << lambda;
    EXPECT_LT(energy, previous_bending) << "lambda " << lambda;
    EXPECT_GE(energy, 0) << "lambda " << lambda;
    previous_rms = tps.landmark_rms();
    previous_bending = energy;
  }
}

TEST(ThinPlateSpline, HugeLambdaApproachesTheLeastSquaresAffineFit) {
  const Points source = random_cloud(30, 4);
  const Points target = apply(source, bend);
  Eigen::MatrixXd p(source.rows(), 4);
  p << Eigen::VectorXd::Ones(source.rows()), source;
  const Eigen::Matrix<double, 4, 3> fit = p.colPivHouseholderQr().solve(Eigen::MatrixXd(target));
  const ThinPlateSpline tps(source, target, 1e6);
  EXPECT_LT((tps.affine() - fit.bottomRows(3).transpose()).norm(), 1e-5);
  EXPECT_LT((tps.translation() - fit.row(0).transpose()).norm(), 1e-5);
}

TEST(ThinPlateSpline, HeavyWeightPullsItsLandmarkCloser) {
  const Points source = random_cloud(20, 5);
  const Points target = apply(source, bend);
  const auto residual = [&](const ThinPlateSpline& tps) {
    return (tps(source.row(7).transpose()) - target.row(7).transpose()).norm();
  };
  std::vector<double> weights(20, 1.0);
  const double plain = residual(ThinPlateSpline(source, target, 0.1, weights));
  weights[7] = 1e4;
  const double heavy = residual(ThinPlateSpline(source, target, 0.1, weights));
  EXPECT_GT(plain, 1e-4);
  EXPECT_LT(heavy, plain / 100);
}

TEST(ThinPlateSpline, JacobianMatchesFiniteDifferences) {
  const Points source = random_cloud(15, 6);
  const ThinPlateSpline tps(source, apply(source, bend), 0.001);
  const double h = 1e-6;
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0.41, -0.22, 0.93), Eigen::Vector3d(0.3, -0.1, 1.0)}) {
    Eigen::Matrix3d numeric;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e = h * Eigen::Vector3d::Unit(k);
      numeric.col(k) = (tps(x + e) - tps(x - e)) / (2 * h);
    }
    EXPECT_LT((tps.jacobian(x) - numeric).norm(), 1e-7) << x.transpose();
  }
}

TEST(ThinPlateSpline, WarpMatchesPointEvaluation) {
  const Points source = random_cloud(10, 7);
  const ThinPlateSpline tps(source, apply(source, bend));
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> points = random_cloud(50, 8);
  const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> before = points;
  tps.warp(points);
  for (Eigen::Index i = 0; i < points.rows(); ++i)
    EXPECT_EQ(points.row(i), tps(before.row(i).transpose()).transpose()) << "row " << i;
}

TEST(ThinPlateSpline, IsIndependentOfUnits) {
  const Points source = random_cloud(15, 9);
  const Points target = apply(source, bend);
  const ThinPlateSpline metres(source, target, 0.01);
  const ThinPlateSpline millimetres(1000 * source, 1000 * target, 10.0);
  const Eigen::Vector3d x(0.35, -0.25, 0.95);
  EXPECT_LT((millimetres(1000 * x) - 1000 * metres(x)).norm(), 1e-9);
  EXPECT_NEAR(millimetres.landmark_rms(), 1000 * metres.landmark_rms(), 1e-9);
}

TEST(ThinPlateSpline, RejectsBadInputs) {
  const Points source = random_cloud(6, 10);
  const Points target = apply(source, bend);
  EXPECT_THROW(ThinPlateSpline(source, target.topRows(5)), std::invalid_argument);
  EXPECT_THROW(ThinPlateSpline(source.topRows(3), target.topRows(3)), std::invalid_argument);
  Points nan = source;
  nan(2, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ThinPlateSpline(nan, target), std::invalid_argument);
  EXPECT_THROW(ThinPlateSpline(source, nan), std::invalid_argument);
  EXPECT_THROW(ThinPlateSpline(source, target, -1.0), std::invalid_argument);
  EXPECT_THROW(ThinPlateSpline(source, target, std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(ThinPlateSpline(source, target, 0.1, std::vector<double>(5, 1.0)), std::invalid_argument);
  std::vector<double> weights(6, 1.0);
  weights[4] = 0;
  EXPECT_THROW(ThinPlateSpline(source, target, 0.1, weights), std::invalid_argument);
  weights[4] = -2;
  EXPECT_THROW(ThinPlateSpline(source, target, 0.1, weights), std::invalid_argument);
}

TEST(ThinPlateSpline, RejectsCoplanarCollinearAndCoincidentSources) {
  // Points in a tilted plane through (0.4, -0.2, 0.9), with a thickness `offset` off it.
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const auto plane = [&](double offset) {
    Points p(8, 3);
    for (Eigen::Index i = 0; i < 8; ++i) {
      const Eigen::Vector3d local(0.1 * std::cos(i), 0.1 * std::sin(2.0 * i), i % 2 ? offset : -offset);
      p.row(i) = (tilt * local + Eigen::Vector3d(0.4, -0.2, 0.9)).transpose();
    }
    return p;
  };
  EXPECT_THROW(ThinPlateSpline(plane(0), apply(plane(0), bend)), std::invalid_argument);
  EXPECT_THROW(ThinPlateSpline(plane(1e-9), apply(plane(1e-9), bend), 0.1), std::invalid_argument);
  EXPECT_NO_THROW(ThinPlateSpline(plane(0.01), apply(plane(0.01), bend)));

  Points line(5, 3);
  for (Eigen::Index i = 0; i < 5; ++i) line.row(i) = Eigen::RowVector3d(0.1, 0.2, 0.3) * static_cast<double>(i);
  EXPECT_THROW(ThinPlateSpline(line, line), std::invalid_argument);
  const Points same = Points::Constant(5, 3, 0.2);
  EXPECT_THROW(ThinPlateSpline(same, same, 0.1), std::invalid_argument);
}

TEST(ThinPlateSpline, DuplicateSourcesNeedABendingPenalty) {
  Points source = random_cloud(8, 11);
  source.row(5) = source.row(2);
  Points target = apply(source, bend);
  target(5, 0) += 0.01;  // two different targets for one point
  try {
    ThinPlateSpline(source, target);
    FAIL() << "duplicate sources were accepted with lambda = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("coincide"), std::string::npos) << e.what();
  }
  const ThinPlateSpline smoothed(source, target, 0.01);
  // The smoothing spline meets the duplicated point half-way between its two targets.
  const Eigen::Vector3d mid = (target.row(2) + target.row(5)).transpose() / 2;
  EXPECT_LT(std::abs(smoothed(source.row(2).transpose()).x() - mid.x()), 1e-3);
}

}  // namespace
}  // namespace msk::scaling
