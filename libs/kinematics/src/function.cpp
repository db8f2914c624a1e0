#include <kinematics/function.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <string>

namespace msk::kinematics {
namespace {

using io::osim::FunctionType;

std::string class_of(const io::osim::Function& f) {
  switch (f.type) {
    case FunctionType::constant:
      return "Constant";
    case FunctionType::linear_function:
      return "LinearFunction";
    case FunctionType::polynomial_function:
      return "PolynomialFunction";
    case FunctionType::simm_spline:
      return "SimmSpline";
    case FunctionType::natural_cubic_spline:
      return "NaturalCubicSpline";
    case FunctionType::piecewise_linear_function:
      return "PiecewiseLinearFunction";
    case FunctionType::piecewise_constant_function:
      return "PiecewiseConstantFunction";
    case FunctionType::unsupported:
      return f.class_name;
  }
  return "?";
}

void check_points(const io::osim::Function& f) {
  if (f.x.empty() || f.x.size() != f.y.size())
    throw KinematicsError("osim " + class_of(f) + ": " + std::to_string(f.x.size()) + " x and " +
                          std::to_string(f.y.size()) + " y values");
  for (size_t i = 1; i < f.x.size(); ++i)
    if (!(f.x[i] > f.x[i - 1]))
      throw KinematicsError("osim " + class_of(f) + ": x values do not increase at point " + std::to_string(i + 1));
}

/// The knot interval holding x: i with x[i] <= x <= x[i+1] (n >= 2; clamped to the ends).
size_t interval_of(const std::vector<double>& xs, double x) {
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const auto i = static_cast<size_t>(std::max<std::ptrdiff_t>(it - xs.begin() - 1, 0));
  return std::min(i, xs.size() - 2);
}

/// Second derivatives at the knots of the cubic spline through the points: natural (zero at
/// the ends) or OpenSim's SimmSpline (third derivative at each end that of the cubic through
/// the four end points; zero for three points).
std::vector<double> knot_second_derivatives(const std::vector<double>& xs, const std::vector<double>& ys,
                                            bool natural) {
  const size_t n = xs.size();
  std::vector<double> h(n - 1), slope(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    h[i] = xs[i + 1] - xs[i];
    slope[i] = (ys[i + 1] - ys[i]) / h[i];
  }
  const auto ni = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(ni, ni);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(ni);
  for (Eigen::Index i = 1; i + 1 < ni; ++i) {
    const auto k = static_cast<size_t>(i);
    a(i, i - 1) = h[k - 1];
    a(i, i) = 2 * (h[k - 1] + h[k]);
    a(i, i + 1) = h[k];
    rhs[i] = 6 * (slope[k] - slope[k - 1]);
  }
  if (natural) {
    a(0, 0) = 1;
    a(ni - 1, ni - 1) = 1;
  } else {
    // Third divided difference of four consecutive points from `s`.
    const auto third = [&](size_t s) {
      const double d2a = (slope[s + 1] - slope[s]) / (xs[s + 2] - xs[s]);
      const double d2b = (slope[s + 2] - slope[s + 1]) / (xs[s + 3] - xs[s + 1]);
      return (d2b - d2a) / (xs[s + 3] - xs[s]);
    };
    a(0, 0) = -1;
    a(0, 1) = 1;
    a(ni - 1, ni - 2) = -1;
    a(ni - 1, ni - 1) = 1;
    if (n > 3) {
      rhs[0] = 6 * h[0] * third(0);
      rhs[ni - 1] = 6 * h[n - 2] * third(n - 4);
    }
  }
  const Eigen::VectorXd m = a.partialPivLu().solve(rhs);
  return {m.data(), m.data() + m.size()};
}

}  // namespace

Function::Function() : kind_(Kind::polynomial), c_{1.0, 0.0} {}

Function::Function(const io::osim::Function& f) : scale_(f.scale) {
  switch (f.type) {
    case FunctionType::constant:
      kind_ = Kind::constant;
      c_ = {f.value};
      return;
    case FunctionType::linear_function:
      if (f.coefficients.size() != 2)
        throw KinematicsError("osim LinearFunction: " + std::to_string(f.coefficients.size()) + " coefficients, not 2");
      kind_ = Kind::polynomial;
      c_ = f.coefficients;
      return;
    case FunctionType::polynomial_function:
      kind_ = Kind::polynomial;
      c_ = f.coefficients.empty() ? std::vector<double>{0.0} : f.coefficients;
      return;
    case FunctionType::simm_spline:
    case FunctionType::natural_cubic_spline:
    case FunctionType::piecewise_linear_function:
    case FunctionType::piecewise_constant_function:
      break;
    case FunctionType::unsupported:
      throw KinematicsError("osim function class '" + f.class_name + "' cannot be evaluated");
  }
  check_points(f);
  x_ = f.x;
  y_ = f.y;
  if (f.type == FunctionType::piecewise_constant_function) {
    kind_ = Kind::piecewise_constant;
    return;
  }
  kind_ = Kind::piecewise_linear;
  if (x_.size() < 3 || f.type == FunctionType::piecewise_linear_function) return;
  kind_ = Kind::cubic;
  const auto m = knot_second_derivatives(x_, y_, f.type == FunctionType::natural_cubic_spline);
  const size_t n = x_.size();
  b_.resize(n);
  m_ = m;
  d_.resize(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    const double h = x_[i + 1] - x_[i], slope = (y_[i + 1] - y_[i]) / h;
    b_[i] = slope - h * (2 * m[i] + m[i + 1]) / 6;
    d_[i] = (m[i + 1] - m[i]) / (6 * h);
  }
  // b_[n-1]: the slope at the last knot, for extrapolating past it.
  const double h = x_[n - 1] - x_[n - 2];
  b_[n - 1] = (y_[n - 1] - y_[n - 2]) / h + h * (m[n - 2] + 2 * m[n - 1]) / 6;
}

double Function::value(double x) const {
  double v = 0;
  switch (kind_) {
    case Kind::constant:
      v = c_[0];
      break;
    case Kind::polynomial:
      for (const double c : c_) v = v * x + c;
      break;
    case Kind::piecewise_constant: {
      const auto it = std::upper_bound(x_.begin(), x_.end(), x);
      v = it == x_.begin() ? y_.front() : y_[static_cast<size_t>(it - x_.begin() - 1)];
      break;
    }
    case Kind::piecewise_linear: {
      if (x_.size() == 1) {
        v = y_[0];
        break;
      }
      const size_t i = interval_of(x_, x);
      v = y_[i] + (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]) * (x - x_[i]);
      break;
    }
    case Kind::cubic: {
      const size_t n = x_.size();
      if (x < x_.front()) {
        v = y_[0] + (x - x_[0]) * b_[0];
      } else if (x > x_.back()) {
        v = y_[n - 1] + (x - x_[n - 1]) * b_[n - 1];
      } else {
        const size_t i = interval_of(x_, x);
        const double t = x - x_[i];
        v = y_[i] + t * (b_[i] + t * (m_[i] / 2 + t * d_[i]));
      }
      break;
    }
  }
  return v * scale_;
}

double Function::derivative(double x) const {
  double d = 0;
  switch (kind_) {
    case Kind::constant:
    case Kind::piecewise_constant:
      return 0;
    case Kind::polynomial:
      for (size_t k = 0; k + 1 < c_.size(); ++k) d = d * x + c_[k] * static_cast<double>(c_.size() - 1 - k);
      break;
    case Kind::piecewise_linear: {
      if (x_.size() == 1) return 0;
      const size_t i = interval_of(x_, x);
      d = (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
      break;
    }
    case Kind::cubic: {
      const size_t n = x_.size();
      if (x < x_.front()) {
        d = b_[0];
      } else if (x > x_.back()) {
        d = b_[n - 1];
      } else {
        const size_t i = interval_of(x_, x);
        const double t = x - x_[i];
        d = b_[i] + t * (m_[i] + 3 * t * d_[i]);
      }
      break;
    }
  }
  return d * scale_;
}

}  // namespace msk::kinematics
