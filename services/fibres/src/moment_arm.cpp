// Tendon excursion: 4th-order least-squares fit of length against angle, differentiated.
#include <fibres/moment_arm.hpp>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace msk::fibres {

double Polynomial::operator()(double x) const {
  double value = 0;
  for (Eigen::Index i = coefficients.size() - 1; i >= 0; --i) value = value * x + coefficients(i);
  return value;
}

Polynomial Polynomial::derivative() const {
  if (coefficients.size() <= 1) return {Eigen::VectorXd::Zero(1)};
  Eigen::VectorXd d(coefficients.size() - 1);
  for (Eigen::Index i = 1; i < coefficients.size(); ++i) d(i - 1) = static_cast<double>(i) * coefficients(i);
  return {d};
}

namespace {

/// The coefficients of p(s) re-expressed in x, where s = (x − centre) / scale.
Eigen::VectorXd unscale(const Eigen::VectorXd& c, double centre, double scale) {
  const Eigen::Index n = c.size();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
  // (x − centre)^i / scale^i expanded by the binomial theorem.
  for (Eigen::Index i = 0; i < n; ++i) {
    double binomial = 1;
    for (Eigen::Index j = 0; j <= i; ++j) {
      out(j) +=
          c(i) * binomial * std::pow(-centre, static_cast<double>(i - j)) / std::pow(scale, static_cast<double>(i));
      binomial = binomial * static_cast<double>(i - j) / static_cast<double>(j + 1);
    }
  }
  return out;
}

}  // namespace

Polynomial fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree) {
  if (degree < 0 || degree > 10)
    throw std::invalid_argument("fit_polynomial: degree " + std::to_string(degree) + " is outside [0, 10]");
  if (x.size() != y.size())
    throw std::invalid_argument("fit_polynomial: " + std::to_string(x.size()) + " abscissae for " +
                                std::to_string(y.size()) + " values");
  for (size_t i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      throw std::invalid_argument("fit_polynomial: sample " + std::to_string(i) + " is not finite");
  if (std::set<double>(x.begin(), x.end()).size() < static_cast<size_t>(degree) + 1)
    throw std::invalid_argument("fit_polynomial: fewer than " + std::to_string(degree + 1) + " distinct abscissae");
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  const double centre = 0.5 * (*lo + *hi);
  const double scale = *hi > *lo ? 0.5 * (*hi - *lo) : 1.0;
  Eigen::MatrixXd vandermonde(static_cast<Eigen::Index>(x.size()), degree + 1);
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(x.size()));
  for (size_t i = 0; i < x.size(); ++i) {
    const double s = (x[i] - centre) / scale;
    double power = 1;
    for (int j = 0; j <= degree; ++j, power *= s) vandermonde(static_cast<Eigen::Index>(i), j) = power;
    rhs(static_cast<Eigen::Index>(i)) = y[i];
  }
  const Eigen::VectorXd c = vandermonde.colPivHouseholderQr().solve(rhs);
  return {unscale(c, centre, scale)};
}

std::vector<double> moment_arms(const std::vector<double>& angles_rad, const std::vector<double>& lengths_m) {
  const Polynomial slope = fit_polynomial(angles_rad, lengths_m, 4).derivative();
  std::vector<double> out;
  out.reserve(angles_rad.size());
  for (const double angle : angles_rad) out.push_back(-slope(angle));
  return out;
}

}  // namespace msk::fibres
