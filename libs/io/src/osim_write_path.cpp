// The .osim writer: XML output helpers, functions, muscles with their geometry paths, markers.
#include "osim_write_internal.hpp"

#include <array>
#include <charconv>
#include <set>
#include <stdexcept>

namespace msk::io::osim::detail {

namespace {

constexpr std::array<const char*, 3> kSocket{"socket_x_coordinate", "socket_y_coordinate", "socket_z_coordinate"};
constexpr std::array<const char*, 3> kLocation{"x_location", "y_location", "z_location"};

std::string join(const std::vector<double>& values) {
  std::string s;
  for (const double v : values) s += (s.empty() ? "" : " ") + format_number(v);
  return s;
}

void write_point(XmlOut& out, const Model& model, const PathPoint& p, const std::string& name) {
  static constexpr std::array<const char*, 3> kClass{"PathPoint", "ConditionalPathPoint", "MovingPathPoint"};
  out.open(kClass[static_cast<std::size_t>(p.type)], name);
  out.leaf("socket_parent_frame", body_path(model, p.body));
  if (p.type != PathPointType::moving_path_point) out.leaf("location", p.location);
  if (p.type == PathPointType::conditional_path_point) {
    out.leaf("socket_coordinate", coordinate_path(model, p.coordinate));
    out.leaf("range", std::vector<double>{p.range[0], p.range[1]});
  }
  if (p.type == PathPointType::moving_path_point) {
    std::string fallback;  // a coordinate for axes that only have a constant location
    for (const auto& c : p.moving_coordinates) fallback = fallback.empty() ? c : fallback;
    for (std::size_t k = 0; k < 3; ++k) {
      const std::string& c = p.moving_coordinates[k].empty() ? fallback : p.moving_coordinates[k];
      if (!c.empty()) out.leaf(kSocket[k], coordinate_path(model, c));
    }
    for (std::size_t k = 0; k < 3; ++k) {
      out.open(kLocation[k]);
      write_function(out, p.location_functions[k].value_or(Function{.value = p.location[static_cast<Eigen::Index>(k)]}),
                     nullptr);
      out.close();
    }
  }
  out.close();
}

void write_path(XmlOut& out, const Model& model, const Muscle& m) {
  out.open("GeometryPath", std::string("geometrypath"));
  out.open("PathPointSet");
  out.open("objects");
  std::set<std::string> used;
  for (std::size_t i = 0; i < m.path_points.size(); ++i) {
    const PathPoint& p = m.path_points[i];
    const bool repeated = !used.insert(p.name).second;
    write_point(out, model, p, repeated ? p.name + "_" + std::to_string(i + 1) : p.name);
  }
  out.close();
  out.close();
  out.open("PathWrapSet");
  out.open("objects");
  for (std::size_t i = 0; i < m.path_wraps.size(); ++i) {
    const PathWrap& w = m.path_wraps[i];
    out.open("PathWrap", "pathwrap_" + std::to_string(i + 1));
    out.leaf("wrap_object", w.wrap_object);
    out.leaf("method", w.method);
    out.leaf("range", std::to_string(w.range[0]) + " " + std::to_string(w.range[1]));
    out.close();
  }
  out.close();
  out.close();
  out.close();
}

}  // namespace

void XmlOut::open(const char* tag, const std::string* name) {
  printer_.OpenElement(tag);
  if (name != nullptr) printer_.PushAttribute("name", name->c_str());
}

void XmlOut::leaf(const char* tag, const std::string& text) {
  printer_.OpenElement(tag);
  printer_.PushText(text.c_str());
  printer_.CloseElement();
}

void XmlOut::leaf(const char* tag, double value) { leaf(tag, format_number(value)); }

void XmlOut::leaf(const char* tag, const Vec3& value) { leaf(tag, join({value.x(), value.y(), value.z()})); }

void XmlOut::leaf(const char* tag, const std::vector<double>& values) { leaf(tag, join(values)); }

std::string format_number(double value) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return std::string(buf.data(), ec == std::errc() ? end : buf.data());
}

std::string body_path(const Model& model, const std::string& body) {
  return body == model.ground.name ? "/" + body : "/bodyset/" + body;
}

std::string coordinate_path(const Model& model, const std::string& coordinate) {
  const Joint* j = model.joint_of_coordinate(coordinate);
  if (j == nullptr) throw std::invalid_argument("write_osim: no joint has coordinate '" + coordinate + "'");
  return "/jointset/" + j->name + "/" + coordinate;
}

void write_function(XmlOut& out, const Function& f, const char* name) {
  static constexpr std::array<const char*, 7> kClass{"Constant",   "LinearFunction",          "PolynomialFunction",
                                                     "SimmSpline", "NaturalCubicSpline",      "PiecewiseLinearFunction",
                                                     "PiecewiseConstantFunction"};
  if (f.type == FunctionType::unsupported) {
    throw std::invalid_argument("write_osim: cannot write function class '" + f.class_name + "'");
  }
  const std::string name_text = name != nullptr ? name : "";
  const std::string* named = name != nullptr ? &name_text : nullptr;
  if (f.scale != 1.0) {
    out.open("MultiplierFunction", named);
    out.open("function");
    Function inner = f;
    inner.scale = 1.0;
    write_function(out, inner, nullptr);
    out.close();
    out.leaf("scale", f.scale);
    out.close();
    return;
  }
  out.open(kClass[static_cast<std::size_t>(f.type)], named);
  switch (f.type) {
    case FunctionType::constant:
      out.leaf("value", f.value);
      break;
    case FunctionType::linear_function:
    case FunctionType::polynomial_function:
      out.leaf("coefficients", f.coefficients);
      break;
    default:
      out.leaf("x", f.x);
      out.leaf("y", f.y);
      break;
  }
  out.close();
}

void write_forces(XmlOut& out, const Model& model, const OsimWriteOptions& options) {
  const bool actuator = options.muscle_class == OsimMuscleClass::path_actuator;
  out.open("ForceSet", std::string("forceset"));
  out.open("objects");
  for (const auto& m : model.muscles) {
    out.open(actuator ? "PathActuator" : "Millard2012EquilibriumMuscle", m.name);
    write_path(out, model, m);
    if (actuator) {
      out.leaf("optimal_force", m.max_isometric_force);
    } else {
      out.leaf("max_isometric_force", m.max_isometric_force);
      out.leaf("optimal_fiber_length", m.optimal_fiber_length);
      out.leaf("tendon_slack_length", m.tendon_slack_length);
      out.leaf("pennation_angle_at_optimal", m.pennation_angle_at_optimal);
    }
    out.close();
  }
  out.close();
  out.open("groups");
  out.close();
  out.close();
}

void write_markers(XmlOut& out, const Model& model) {
  out.open("MarkerSet", std::string("markerset"));
  out.open("objects");
  for (const auto& m : model.markers) {
    out.open("Marker", m.name);
    out.leaf("socket_parent_frame", body_path(model, m.body));
    out.leaf("location", m.location);
    out.leaf("fixed", m.fixed);
    out.close();
  }
  out.close();
  out.open("groups");
  out.close();
  out.close();
}

}  // namespace msk::io::osim::detail
