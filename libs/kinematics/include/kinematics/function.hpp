#pragma once
/// \file OpenSim's functions of one coordinate (the transform axes of a CustomJoint: Constant,
/// LinearFunction, PolynomialFunction, SimmSpline, NaturalCubicSpline, piecewise linear and
/// constant, each times its MultiplierFunction scale), prepared once and evaluated with their
/// first derivative.
#include <io/osim_model.hpp>

#include <stdexcept>
#include <vector>

namespace msk::kinematics {

/// A model the kinematics cannot use; the message names the joint, axis or function.
class KinematicsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Function {
 public:
  /// The identity, f(x) = x.
  Function();
  /// Prepares `f` (a spline's coefficients are solved here, once).
  /// \throws KinematicsError for an unsupported class, spline points that do not increase, or
  /// a LinearFunction without two coefficients.
  explicit Function(const io::osim::Function& f);

  /// f(x) (the scale applied). Splines continue linearly outside their knots, as OpenSim's do.
  double value(double x) const;
  /// f'(x).
  double derivative(double x) const;
  /// Whether f is the same for every x.
  bool is_constant() const noexcept { return kind_ == Kind::constant; }

 private:
  enum class Kind { constant, polynomial, cubic, piecewise_linear, piecewise_constant };
  Kind kind_ = Kind::polynomial;
  double scale_ = 1;
  std::vector<double> c_;          // polynomial: coefficients, highest order first; constant: {value}
  std::vector<double> x_, y_;      // knots
  std::vector<double> b_, m_, d_;  // cubic: per knot interval, f = y + t (b + t (m/2 + t d))
};

}  // namespace msk::kinematics
