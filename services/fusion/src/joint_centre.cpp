#include <fusion/joint_centre.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace msk::fusion {
namespace {

size_t count_samples(const MarkerTrajectories& markers, size_t min_per_marker, const char* who) {
  if (markers.empty()) throw std::invalid_argument(std::string(who) + ": no markers");
  size_t n = 0;
  for (size_t i = 0; i < markers.size(); ++i) {
    if (markers[i].size() < min_per_marker)
      throw std::invalid_argument(std::string(who) + ": marker " + std::to_string(i) + " has " +
                                  std::to_string(markers[i].size()) + " samples");
    n += markers[i].size();
  }
  return n;
}

// Objective of Kirk et al.: mean over markers of the variance of |c - p|; gradient in `g`.
double variance_objective(const MarkerTrajectories& markers, const Eigen::Vector3d& c, Eigen::Vector3d* g) {
  double f = 0;
  if (g) g->setZero();
  std::vector<double> d;
  for (const auto& traj : markers) {
    d.resize(traj.size());
    double mean = 0;
    for (size_t t = 0; t < traj.size(); ++t) mean += d[t] = (c - traj[t]).norm();
    mean /= static_cast<double>(traj.size());
    const double inv_t = 1.0 / static_cast<double>(traj.size());
    for (size_t t = 0; t < traj.size(); ++t) {
      const double r = d[t] - mean;
      f += r * r * inv_t;
      // The derivative of the mean cancels: sum_t r_t = 0.
      if (g && d[t] > 0) *g += 2 * inv_t * r * (c - traj[t]) / d[t];
    }
  }
  const double inv_m = 1.0 / static_cast<double>(markers.size());
  if (g) *g *= inv_m;
  return f * inv_m;
}

// Gauss–Newton curvature of the objective at c: (2 / markers) sum_i (1 / T_i) sum_t j j^T with
// j = u_t - mean(u), u_t the unit vector from p_t to c.
Eigen::Matrix3d curvature(const MarkerTrajectories& markers, const Eigen::Vector3d& c) {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  std::vector<Eigen::Vector3d> u;
  for (const auto& traj : markers) {
    u.resize(traj.size());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (size_t t = 0; t < traj.size(); ++t) {
      const double d = (c - traj[t]).norm();
      u[t] = d > 0 ? Eigen::Vector3d((c - traj[t]) / d) : Eigen::Vector3d::Zero();
      mean += u[t];
    }
    mean /= static_cast<double>(traj.size());
    Eigen::Matrix3d hi = Eigen::Matrix3d::Zero();
    for (const auto& v : u) hi += (v - mean) * (v - mean).transpose();
    h += 2 * hi / static_cast<double>(traj.size());
  }
  return h / static_cast<double>(markers.size());
}

// Residual spread, standard error and confidence from the Gauss–Newton curvature.
void fill_statistics(const MarkerTrajectories& markers, JointCentreEstimate& e) {
  Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
  double ssr = 0;
  size_t n = 0;
  for (const auto& traj : markers) {
    Eigen::Vector3d mean_u = Eigen::Vector3d::Zero();
    double mean_d = 0;
    std::vector<double> d(traj.size());
    std::vector<Eigen::Vector3d> u(traj.size());
    for (size_t t = 0; t < traj.size(); ++t) {
      d[t] = (e.centre - traj[t]).norm();
      u[t] = d[t] > 0 ? Eigen::Vector3d((e.centre - traj[t]) / d[t]) : Eigen::Vector3d::Zero();
      mean_d += d[t];
      mean_u += u[t];
    }
    mean_d /= static_cast<double>(traj.size());
    mean_u /= static_cast<double>(traj.size());
    for (size_t t = 0; t < traj.size(); ++t) {
      const Eigen::Vector3d j = u[t] - mean_u;  // d(r_t)/dc, r_t = d_t - mean(d)
      jtj += j * j.transpose();
      ssr += (d[t] - mean_d) * (d[t] - mean_d);
    }
    n += traj.size();
  }
  e.samples = n;
  e.rms_deviation_m = std::sqrt(ssr / static_cast<double>(n));
  const double dof = static_cast<double>(n) - static_cast<double>(markers.size()) - 3.0;
  const double s2 = dof > 0 ? ssr / dof : 0.0;
  const Eigen::Vector3d lambda = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(jtj).eigenvalues();
  e.standard_error_m = lambda(0) > 1e-300 ? std::sqrt(s2 / lambda(0)) : std::numeric_limits<double>::infinity();
  if (s2 == 0 && lambda(0) <= 1e-300) e.standard_error_m = std::numeric_limits<double>::infinity();
  // Motion close to one plane leaves the centre along the rotation axis undetermined: the
  // conditioning (smallest over largest curvature, square root) scales the confidence down.
  e.conditioning = lambda(2) > 0 ? std::sqrt(std::max(0.0, lambda(0)) / lambda(2)) : 0.0;
  e.confidence = std::isfinite(e.standard_error_m) ? std::exp(-e.standard_error_m / 0.002) : 0.0;
  e.confidence *= std::min(1.0, e.conditioning / 0.2);
}

}  // namespace

JointCentreEstimate fit_joint_centre_sphere(const MarkerTrajectories& markers) {
  const size_t n = count_samples(markers, 1, "sphere fit");
  if (n < 4) throw std::invalid_argument("sphere fit: " + std::to_string(n) + " samples, need 4");
  // |p|^2 = 2 c.p + k_i, unknowns c (3) and one k_i per marker.
  const Eigen::Index cols = 3 + static_cast<Eigen::Index>(markers.size());
  Eigen::MatrixXd a(static_cast<Eigen::Index>(n), cols);
  Eigen::VectorXd b(static_cast<Eigen::Index>(n));
  a.setZero();
  Eigen::Index row = 0;
  // Centre the data for conditioning; the centre is shifted back afterwards.
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (const auto& traj : markers)
    for (const auto& p : traj) origin += p;
  origin /= static_cast<double>(n);
  for (size_t i = 0; i < markers.size(); ++i)
    for (const auto& p0 : markers[i]) {
      const Eigen::Vector3d p = p0 - origin;
      a.row(row).head<3>() = 2 * p.transpose();
      a(row, 3 + static_cast<Eigen::Index>(i)) = 1;
      b(row++) = p.squaredNorm();
    }
  const Eigen::VectorXd x = a.colPivHouseholderQr().solve(b);
  JointCentreEstimate e;
  e.centre = x.head<3>() + origin;
  e.converged = x.allFinite();
  if (!e.converged) e.centre = origin;
  fill_statistics(markers, e);
  return e;
}

JointCentreEstimate fit_joint_centre_kirk(const MarkerTrajectories& markers, const Eigen::Vector3d& initial,
                                          const KirkOptions& options) {
  count_samples(markers, 2, "Kirk joint centre");
  JointCentreEstimate e;
  Eigen::Vector3d c = initial, g, dir;
  double f = variance_objective(markers, c, &g);
  dir = -g;
  double trial = std::min(1.0, 0.01 / std::max(g.norm(), 1e-300));
  for (e.iterations = 0; e.iterations < options.max_iterations; ++e.iterations) {
    if (g.norm() < options.gradient_tolerance) {
      e.converged = true;
      break;
    }
    if (dir.dot(g) >= 0) dir = -g;  // not a descent direction: restart
    // Backtracking (Armijo) line search from a step scaled to the objective's size.
    // Step length from the Gauss–Newton curvature along the direction (exact for a quadratic),
    // then Armijo backtracking.
    const double curv = dir.dot(curvature(markers, c) * dir);
    double step = curv > 0 ? -g.dot(dir) / curv : trial;
    Eigen::Vector3d c_new, g_new;
    double f_new = f;
    int tries = 0;
    for (; tries < 60; ++tries) {
      c_new = c + step * dir;
      f_new = variance_objective(markers, c_new, &g_new);
      if (f_new <= f + 1e-4 * step * g.dot(dir)) break;
      step *= 0.5;
    }
    if (tries == 60) {
      e.converged = true;  // no further decrease is representable: at the minimum
      break;
    }
    // Polak–Ribière+, restarted every 3 iterations (the problem has 3 unknowns).
    const double beta = (e.iterations + 1) % 3 == 0 ? 0.0 : std::max(0.0, g_new.dot(g_new - g) / g.dot(g));
    const double moved = (c_new - c).norm();
    c = c_new;
    f = f_new;
    if (moved < options.step_tolerance_m) {
      e.converged = true;
      ++e.iterations;
      break;
    }
    g = g_new;
    dir = -g + beta * dir;
    // The next trial step: larger when this one was accepted at once.
    trial = tries == 0 ? 4 * step : step;
  }
  e.centre = c;
  fill_statistics(markers, e);
  return e;
}

}  // namespace msk::fusion
