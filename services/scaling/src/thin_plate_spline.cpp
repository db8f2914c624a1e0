#include <scaling/thin_plate_spline.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace msk::scaling {
namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

// Thickness / extent of the source cloud below which it counts as coplanar (or collinear): the
// smallest over the largest eigenvalue of the centred covariance, i.e. this squared. Below it the
// affine block P is numerically rank deficient and A is undetermined in the thin direction.
constexpr double kMinCovarianceRatio = 1e-12;
// Source points closer than this fraction of the cloud's RMS radius are duplicates: with
// lambda = 0 they demand two values at one point, and the kernel block is singular.
constexpr double kDuplicateRelative = 1e-9;
// Reciprocal condition (estimate) of the reduced kernel system below which the fit is rejected.
constexpr double kMinRcond = 1e-13;

[[noreturn]] void fail(const std::string& why) { throw std::invalid_argument("ThinPlateSpline: " + why); }

void check_inputs(const Points& source, const Points& target, double lambda, const std::vector<double>& weights) {
  if (source.rows() != target.rows())
    fail(std::to_string(source.rows()) + " source points but " + std::to_string(target.rows()) + " targets");
  if (source.rows() < 4) fail("needs at least 4 landmarks, got " + std::to_string(source.rows()));
  if (!source.allFinite()) fail("a source point is not finite");
  if (!target.allFinite()) fail("a target point is not finite");
  if (!std::isfinite(lambda) || lambda < 0) fail("lambda must be finite and >= 0, got " + std::to_string(lambda));
  if (!weights.empty() && static_cast<Eigen::Index>(weights.size()) != source.rows())
    fail(std::to_string(weights.size()) + " weights for " + std::to_string(source.rows()) + " landmarks");
  for (size_t i = 0; i < weights.size(); ++i)
    if (!std::isfinite(weights[i]) || weights[i] <= 0)
      fail("weight " + std::to_string(i) + " must be finite and > 0, got " + std::to_string(weights[i]));
}

/// Throws if the centred sources span less than 3 dimensions (relative to their own extent).
void check_not_coplanar(const Points& centred) {
  const Eigen::Matrix3d covariance = centred.transpose() * centred / static_cast<double>(centred.rows());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d e = eigen.eigenvalues();  // ascending
  if (!(e[2] > 0)) fail("all source points coincide");
  if (e[0] <= kMinCovarianceRatio * e[2])
    fail("source points are coplanar (or collinear): centred covariance eigenvalue ratio " +
         std::to_string(e[0] / e[2]) + ", the affine part is undetermined");
}

/// Throws naming the first pair of source points that coincide (within `tolerance`).
void check_no_duplicates(const Points& source, double tolerance) {
  const double tolerance2 = tolerance * tolerance;
  for (Eigen::Index i = 0; i < source.rows(); ++i)
    for (Eigen::Index j = i + 1; j < source.rows(); ++j)
      if ((source.row(i) - source.row(j)).squaredNorm() <= tolerance2)
        fail("source points " + std::to_string(i) + " and " + std::to_string(j) +
             " coincide (use lambda > 0 to average them)");
}

}  // namespace

// Sign convention. With φ(r) = r the bending energy is -wᵀKw (K_ij = |p_i - p_j|), so the smoothing
// system for the header's w is (K - λW⁻¹) w + P a = y. We solve the equivalent, better-posed system
// in c = -w, (Φ + λW⁻¹) c + P a = y with Φ = -K, whose block Q₂ᵀ(Φ + λW⁻¹)Q₂ on the null space of Pᵀ
// is symmetric positive definite for distinct points or λ > 0 ("kernel diagonal increased by λ/w_i").
// Solving (K + λW⁻¹) literally would become singular at some λ > 0 and not tend to the affine fit.
//
// The solve eliminates the constraint Pᵀc = 0 with a QR of P (c = Q₂γ), so only an SPD system is
// factored (Cholesky, with a condition estimate), and runs on centred coordinates scaled to unit
// RMS radius so that P is well conditioned whatever the units or the cloud's position.
ThinPlateSpline::ThinPlateSpline(const Eigen::Matrix<double, Eigen::Dynamic, 3>& source,
                                 const Eigen::Matrix<double, Eigen::Dynamic, 3>& target, double lambda,
                                 const std::vector<double>& weights) {
  check_inputs(source, target, lambda, weights);
  const Eigen::Index n = source.rows();
  const Eigen::RowVector3d mean = source.colwise().mean();
  const Points centred = source.rowwise() - mean;
  check_not_coplanar(centred);
  const double scale = std::sqrt(centred.rowwise().squaredNorm().mean());  // > 0 after the checks
  if (lambda == 0) check_no_duplicates(source, kDuplicateRelative * scale);
  const Points unit = centred / scale;

  Eigen::MatrixXd p(n, 4);
  p.col(0).setOnes();
  p.rightCols(3) = unit;
  // Φ + λW⁻¹ in scaled units: Φ scales with 1/scale and so does λ (metres).
  Eigen::MatrixXd kernel(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) kernel(i, j) = -(unit.row(i) - unit.row(j)).norm();
  for (Eigen::Index i = 0; i < n; ++i)
    kernel(i, i) += lambda / scale / (weights.empty() ? 1.0 : weights[static_cast<size_t>(i)]);

  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(p);
  const Eigen::MatrixXd q = qr.householderQ();
  const Eigen::MatrixXd q2 = q.rightCols(n - 4);
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(n, 3);
  if (n > 4) {
    const Eigen::MatrixXd reduced = q2.transpose() * kernel * q2;
    const Eigen::LLT<Eigen::MatrixXd> llt(reduced);
    const double rcond = llt.info() == Eigen::Success ? llt.rcond() : 0.0;
    if (!(rcond >= kMinRcond))
      fail("the kernel system is singular or ill-conditioned (reciprocal condition " + std::to_string(rcond) +
           "): nearly coincident source points? try lambda > 0");
    c = q2 * llt.solve(q2.transpose() * target);
  }
  // P a = y - (Φ + λW⁻¹) c is consistent by construction; R a = Q₁ᵀ(...) solves it exactly.
  const Eigen::Matrix<double, 4, 3> a = qr.matrixQR().topLeftCorner(4, 4).triangularView<Eigen::Upper>().solve(
      q.leftCols(4).transpose() * (target - kernel * c));
  if (!a.allFinite() || !c.allFinite()) fail("the solve produced non-finite coefficients");

  // Back to metres: f(x) = a₀ + ((x - mean)/scale)ᵀ a₁..₃ + Σ c_i (-|x - p_i|/scale).
  source_ = source;
  w_ = -c / scale;
  a_ = a.bottomRows(3).transpose() / scale;
  b_ = a.row(0).transpose() - a_ * mean.transpose();

  double sum2 = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    sum2 += ((*this)(source.row(i).transpose()) - target.row(i).transpose()).squaredNorm();
  rms_ = std::sqrt(sum2 / static_cast<double>(n));
}

Eigen::Vector3d ThinPlateSpline::operator()(const Eigen::Vector3d& x) const {
  Eigen::Vector3d y = a_ * x + b_;
  for (Eigen::Index i = 0; i < source_.rows(); ++i)
    y += w_.row(i).transpose() * (x - source_.row(i).transpose()).norm();
  return y;
}

// d|x - p|/dx = (x - p)ᵀ/|x - p|; at a landmark itself the kernel has a cone point and we take the
// zero subgradient, which is the mean of the one-sided derivatives.
Eigen::Matrix3d ThinPlateSpline::jacobian(const Eigen::Vector3d& x) const {
  Eigen::Matrix3d j = a_;
  for (Eigen::Index i = 0; i < source_.rows(); ++i) {
    const Eigen::Vector3d d = x - source_.row(i).transpose();
    const double r = d.norm();
    if (r > 0) j += w_.row(i).transpose() * (d.transpose() / r);
  }
  return j;
}

void ThinPlateSpline::warp(Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>& points) const {
  for (Eigen::Index i = 0; i < points.rows(); ++i) points.row(i) = (*this)(points.row(i).transpose()).transpose();
}

}  // namespace msk::scaling
