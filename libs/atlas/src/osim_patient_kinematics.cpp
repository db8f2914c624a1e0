// OpenSim functions and forward kinematics (see atlas/osim_patient.hpp).
#include <atlas/osim_patient.hpp>

#include "osim_patient_internal.hpp"

#include <model/errors.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>

namespace msk::atlas {

using model::ModelError;
using Vec3 = Eigen::Vector3d;

namespace {

std::string function_name(const io::osim::Function& f) {
  switch (f.type) {
    case io::osim::FunctionType::constant: return "Constant";
    case io::osim::FunctionType::linear_function: return "LinearFunction";
    case io::osim::FunctionType::polynomial_function: return "PolynomialFunction";
    case io::osim::FunctionType::simm_spline: return "SimmSpline";
    case io::osim::FunctionType::natural_cubic_spline: return "NaturalCubicSpline";
    case io::osim::FunctionType::piecewise_linear_function: return "PiecewiseLinearFunction";
    case io::osim::FunctionType::piecewise_constant_function: return "PiecewiseConstantFunction";
    case io::osim::FunctionType::unsupported: return f.class_name;
  }
  return "?";
}

void check_points(const io::osim::Function& f) {
  if (f.x.empty() || f.x.size() != f.y.size())
    throw ModelError("osim " + function_name(f) + ": " + std::to_string(f.x.size()) + " x and " +
                     std::to_string(f.y.size()) + " y values");
  for (size_t i = 1; i < f.x.size(); ++i)
    if (!(f.x[i] > f.x[i - 1]))
      throw ModelError("osim " + function_name(f) + ": x values do not increase at point " + std::to_string(i + 1));
}

// The knot interval holding x: i with x[i] <= x <= x[i+1] (x within the knots, n >= 2).
size_t interval_of(const std::vector<double>& xs, double x) {
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const auto i = static_cast<size_t>(std::max<std::ptrdiff_t>(it - xs.begin() - 1, 0));
  return std::min(i, xs.size() - 2);
}

double piecewise_linear(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (xs.size() == 1) return ys[0];
  const size_t i = x < xs.front() ? 0 : x > xs.back() ? xs.size() - 2 : interval_of(xs, x);
  const double slope = (ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]);
  return ys[i] + slope * (x - xs[i]);
}

// A cubic spline through the points from its knot second derivatives m: natural (m at the
// ends zero) or OpenSim's SimmSpline (third derivative at each end that of the cubic through
// the four end points; zero for three points).
double cubic_spline(const std::vector<double>& xs, const std::vector<double>& ys, double x, bool natural) {
  const size_t n = xs.size();
  if (n == 1) return ys[0];
  if (n == 2) return piecewise_linear(xs, ys, x);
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
    auto third = [&](size_t s) {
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
  if (x < xs.front()) return ys[0] + (x - xs[0]) * (slope[0] - h[0] * (2 * m[0] + m[1]) / 6);
  if (x > xs.back())
    return ys[n - 1] + (x - xs[n - 1]) * (slope[n - 2] + h[n - 2] * (m[ni - 2] + 2 * m[ni - 1]) / 6);
  const size_t i = interval_of(xs, x);
  const auto ii = static_cast<Eigen::Index>(i);
  const double t = x - xs[i];
  const double b = slope[i] - h[i] * (2 * m[ii] + m[ii + 1]) / 6;
  return ys[i] + t * (b + t * (m[ii] / 2 + t * (m[ii + 1] - m[ii]) / (6 * h[i])));
}

}  // namespace

double evaluate_osim_function(const io::osim::Function& f, double x) {
  using io::osim::FunctionType;
  double v = 0;
  switch (f.type) {
    case FunctionType::constant:
      v = f.value;
      break;
    case FunctionType::linear_function:
      if (f.coefficients.size() != 2)
        throw ModelError("osim LinearFunction: " + std::to_string(f.coefficients.size()) + " coefficients, not 2");
      v = f.coefficients[0] * x + f.coefficients[1];
      break;
    case FunctionType::polynomial_function:
      for (const double c : f.coefficients) v = v * x + c;
      break;
    case FunctionType::simm_spline:
    case FunctionType::natural_cubic_spline:
      check_points(f);
      v = cubic_spline(f.x, f.y, x, f.type == FunctionType::natural_cubic_spline);
      break;
    case FunctionType::piecewise_linear_function:
      check_points(f);
      v = piecewise_linear(f.x, f.y, x);
      break;
    case FunctionType::piecewise_constant_function: {
      check_points(f);
      const auto it = std::upper_bound(f.x.begin(), f.x.end(), x);
      v = it == f.x.begin() ? f.y.front() : f.y[static_cast<size_t>(it - f.x.begin() - 1)];
      break;
    }
    case FunctionType::unsupported:
      throw ModelError("osim function class '" + f.class_name + "' cannot be evaluated");
  }
  return v * f.scale;
}

std::map<std::string, double> osim_coordinate_values(const io::OsimModel& osim,
                                                     const std::map<std::string, double>& overrides) {
  std::map<std::string, double> out;
  for (const auto& j : osim.joints)
    for (const auto& c : j.coordinates) out[c.name] = c.default_value;
  for (const auto& [name, value] : overrides) {
    const auto it = out.find(name);
    if (it == out.end()) throw ModelError("osim model '" + osim.name + "': no coordinate named '" + name + "'");
    if (!std::isfinite(value)) throw ModelError("osim coordinate '" + name + "': the pose value is not finite");
    it->second = value;
  }
  return out;
}

namespace detail {

std::vector<OsimAxis> joint_axes(const io::osim::Joint& j) {
  const std::string where = "osim joint '" + j.name + "' (" + j.type + ")";
  auto coordinate = [&](size_t i) {
    if (i >= j.coordinates.size())
      throw ModelError(where + ": has " + std::to_string(j.coordinates.size()) + " coordinates, needs " +
                       std::to_string(i + 1));
    return j.coordinates[i].name;
  };
  const io::osim::Function identity{.type = io::osim::FunctionType::linear_function, .coefficients = {1.0, 0.0}};
  auto rot = [&](size_t i, const Vec3& axis) { return OsimAxis{true, axis, coordinate(i), identity}; };
  auto trans = [&](size_t i, const Vec3& axis) { return OsimAxis{false, axis, coordinate(i), identity}; };
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), z = Vec3::UnitZ();
  if (j.type == "WeldJoint") return {};
  if (j.type == "PinJoint") return {rot(0, z)};
  if (j.type == "SliderJoint") return {trans(0, x)};
  if (j.type == "UniversalJoint") return {rot(0, x), rot(1, y)};
  if (j.type == "BallJoint" || j.type == "GimbalJoint") return {rot(0, x), rot(1, y), rot(2, z)};
  if (j.type == "PlanarJoint") return {rot(0, z), trans(1, x), trans(2, y)};
  if (j.type == "FreeJoint") return {rot(0, x), rot(1, y), rot(2, z), trans(3, x), trans(4, y), trans(5, z)};
  if (j.type != "CustomJoint")
    throw ModelError(where + ": unsupported joint class (Custom, Pin, Weld, Ball, Gimbal, Universal, Free, Slider "
                             "and Planar joints are)");
  std::vector<OsimAxis> out;
  for (size_t i = 0; i < 6; ++i) {
    const auto& t = j.spatial_transform[i];
    const std::string name = i < 3 ? "rotation" + std::to_string(i + 1) : "translation" + std::to_string(i - 2);
    if (t.coordinates.size() > 1)
      throw ModelError(where + ": " + name + " is driven by " + std::to_string(t.coordinates.size()) +
                       " coordinates (one is supported)");
    if (t.function.type == io::osim::FunctionType::unsupported)
      throw ModelError(where + ": " + name + " has an unsupported function class '" + t.function.class_name + "'");
    if (t.axis.norm() < 1e-12) throw ModelError(where + ": " + name + " has a zero axis");
    out.push_back({i < 3, t.axis.normalized(), t.coordinates.empty() ? std::string() : t.coordinates[0], t.function});
  }
  return out;
}

double axis_value(const OsimAxis& a, const std::map<std::string, double>& values, const std::string& joint) {
  if (a.coordinate.empty()) return evaluate_osim_function(a.function, 0.0);
  const auto it = values.find(a.coordinate);
  if (it == values.end())
    throw ModelError("osim joint '" + joint + "': no value for coordinate '" + a.coordinate + "'");
  return evaluate_osim_function(a.function, it->second);
}

model::Pose joint_frame(const Vec3& location, const Vec3& orientation) {
  return {Eigen::Quaterniond(io::osim::rotation_xyz(orientation)).normalized(), location};
}

}  // namespace detail

model::Pose osim_joint_transform(const io::osim::Joint& joint, const std::map<std::string, double>& values) {
  std::map<std::string, double> all = values;
  for (const auto& c : joint.coordinates) all.emplace(c.name, c.default_value);
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  Vec3 p = Vec3::Zero();
  for (const auto& a : detail::joint_axes(joint)) {
    const double v = detail::axis_value(a, all, joint.name);
    if (a.rotation)
      r = r * Eigen::Quaterniond(Eigen::AngleAxisd(v, a.axis));
    else
      p += v * a.axis;
  }
  return {r.normalized(), p};
}

std::map<std::string, model::Pose> osim_body_poses(const io::OsimModel& osim,
                                                   const std::map<std::string, double>& values) {
  std::map<std::string, model::Pose> out{{osim.ground.name, model::Pose{}}};
  // Resolves a body after its parent chain; `chain` detects cycles.
  std::vector<std::string> chain;
  std::function<const model::Pose&(const std::string&)> resolve = [&](const std::string& body) -> const model::Pose& {
    if (const auto it = out.find(body); it != out.end()) return it->second;
    const io::osim::Joint* j = osim.joint_of_child(body);
    if (j == nullptr) throw ModelError("osim body '" + body + "': no joint connects it to the model");
    if (j->reverse) throw ModelError("osim joint '" + j->name + "': reversed joints are not supported");
    if (std::find(chain.begin(), chain.end(), body) != chain.end())
      throw ModelError("osim joint '" + j->name + "': the joints form a cycle through body '" + body + "'");
    chain.push_back(body);
    const model::Pose parent = resolve(j->parent_body);
    chain.pop_back();
    const model::Pose pose = parent * detail::joint_frame(j->location_in_parent, j->orientation_in_parent) *
                             osim_joint_transform(*j, values) *
                             detail::joint_frame(j->location_in_child, j->orientation_in_child).inverse();
    return out.emplace(body, pose).first->second;
  };
  for (const auto& b : osim.bodies) (void)resolve(b.name);
  return out;
}

}  // namespace msk::atlas
