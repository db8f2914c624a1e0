#pragma once
/// \file Moment arms by tendon excursion (An et al. 1984; seed 001 and seed 003): a fibre's
/// length over a joint sweep is fitted with a 4th-order polynomial in the joint angle, and the
/// moment arm is minus its derivative, r(θ) = −dl/dθ, OpenSim's sign convention (a muscle that
/// shortens as the coordinate increases has a positive moment arm about it).
#include <Eigen/Core>

#include <vector>

namespace msk::fibres {

/// A polynomial c0 + c1·x + … + cn·xⁿ.
struct Polynomial {
  Eigen::VectorXd coefficients;  ///< c0 … cn
  /// The value at x.
  double operator()(double x) const;
  /// The derivative.
  Polynomial derivative() const;
};

/// The least-squares polynomial of `degree` through (x_i, y_i), solved on x centred and scaled
/// to [−1, 1] for conditioning and returned in the original variable.
/// \throws std::invalid_argument when the sizes differ, a value is not finite, there are fewer
///   distinct x than degree + 1, or degree is outside [0, 10].
Polynomial fit_polynomial(const std::vector<double>& x, const std::vector<double>& y, int degree);

/// The moment arm (m) at each angle of a sweep from the fibre's lengths there (m) and the joint
/// angles (rad): −d/dθ of the 4th-order least-squares fit.
/// \throws std::invalid_argument as fit_polynomial (at least 5 distinct angles).
std::vector<double> moment_arms(const std::vector<double>& angles_rad, const std::vector<double>& lengths_m);

}  // namespace msk::fibres
