// Least-squares sphere fit (see scaling/patient_landmarks.hpp): an algebraic fit for the start,
// then Gauss–Newton on the geometric distances, which is what the RMS residual reports.
#include <scaling/patient_landmarks.hpp>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <cmath>
#include <stdexcept>
#include <string>

namespace msk::scaling {

namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3>;

// The smallest singular value of the centred cloud over the largest: below this the points lie
// on a plane (or a line) to rounding, and spheres through them are not unique.
constexpr double kCoplanar = 1e-9;
constexpr int kMaxIterations = 100;
constexpr int kMaxHalvings = 40;

[[noreturn]] void fail(const std::string& reason) { throw std::invalid_argument("fit_sphere: " + reason); }

// Algebraic fit on |q|² = 2 c·q + k (linear in c and k), r² = k + |c|². Because the points are
// centred, the constant column makes the mean residual zero, so r² is the mean of |q - c|² and
// never negative.
Eigen::Vector4d algebraic_fit(const Points& q) {
  Eigen::MatrixXd a(q.rows(), 4);
  a.leftCols<3>() = 2 * q;
  a.col(3).setOnes();
  const Eigen::VectorXd b = q.rowwise().squaredNorm();
  const Eigen::Vector4d x = a.colPivHouseholderQr().solve(b);
  const Eigen::Vector3d c = x.head<3>();
  return {c.x(), c.y(), c.z(), std::sqrt(std::max(0.0, x[3] + c.squaredNorm()))};
}

// Sum of squared geometric residuals |q - c| - r.
double cost(const Points& q, const Eigen::Vector4d& s) {
  const Eigen::RowVector3d c = s.head<3>().transpose();
  return ((q.rowwise() - c).rowwise().norm().array() - s[3]).square().sum();
}

// One Gauss–Newton step for (c, r). A point exactly at the centre has no direction; it only
// constrains r.
Eigen::Vector4d gauss_newton_step(const Points& q, const Eigen::Vector4d& s) {
  Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
  Eigen::Vector4d jtr = Eigen::Vector4d::Zero();
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    const Eigen::Vector3d d = q.row(i).transpose() - s.head<3>();
    const double length = d.norm();
    Eigen::Vector4d j;
    j.head<3>() = length > 0 ? Eigen::Vector3d(-d / length) : Eigen::Vector3d::Zero();
    j[3] = -1;
    jtj += j * j.transpose();
    jtr += j * (length - s[3]);
  }
  return jtj.ldlt().solve(-jtr);
}

// Gauss–Newton with step halving, so that the cost never increases even far from the optimum.
Eigen::Vector4d refine(const Points& q, Eigen::Vector4d s) {
  double current = cost(q, s);
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const Eigen::Vector4d step = gauss_newton_step(q, s);
    if (!step.allFinite()) break;
    double factor = 1;
    bool improved = false;
    for (int h = 0; h < kMaxHalvings; ++h, factor /= 2) {
      const Eigen::Vector4d next = s + factor * step;
      const double trial = cost(q, next);
      if (trial <= current) {
        s = next;
        current = trial;
        improved = true;
        break;
      }
    }
    if (!improved || factor * step.norm() < 1e-13 * (1 + std::abs(s[3]))) break;
  }
  return s;
}

}  // namespace

SphereFit fit_sphere(const Points& points) {
  const Eigen::Index n = points.rows();
  if (n < 4) fail(std::to_string(n) + " points; at least 4 are needed");
  if (!points.allFinite()) fail("non-finite coordinates");
  // Centred and scaled to unit RMS radius, so that the tolerances and the normal equations do not
  // depend on where the points are or on their unit.
  const Eigen::RowVector3d mean = points.colwise().mean();
  Points q = points.rowwise() - mean;
  const double scale = std::sqrt(q.squaredNorm() / static_cast<double>(n));
  if (!(scale > 0) || !std::isfinite(scale)) fail("all points coincide");
  q /= scale;
  const Eigen::Vector3d singular = Eigen::JacobiSVD<Points>(q).singularValues();
  if (singular[2] < kCoplanar * singular[0]) fail("points are (nearly) coplanar or collinear: no unique sphere");

  const Eigen::Vector4d s = refine(q, algebraic_fit(q));
  SphereFit fit;
  fit.centre = s.head<3>() * scale + mean.transpose();
  fit.radius = s[3] * scale;
  fit.rms_residual = std::sqrt(cost(q, s) / static_cast<double>(n)) * scale;
  if (!fit.centre.allFinite() || !(fit.radius > 0) || !std::isfinite(fit.radius)) fail("the fit did not converge");
  return fit;
}

}  // namespace msk::scaling
