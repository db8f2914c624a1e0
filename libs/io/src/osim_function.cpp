// OpenSim Function elements (Constant, LinearFunction, splines, MultiplierFunction...).
#include "osim_internal.hpp"

#include <array>
#include <utility>

namespace msk::io::osim::detail {

namespace {

// The classes holding data points x, y.
constexpr std::array<std::pair<std::string_view, FunctionType>, 4> kSplines{{
    {"SimmSpline", FunctionType::simm_spline},
    {"NaturalCubicSpline", FunctionType::natural_cubic_spline},
    {"PiecewiseLinearFunction", FunctionType::piecewise_linear_function},
    {"PiecewiseConstantFunction", FunctionType::piecewise_constant_function},
}};

bool ends_with(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// The first child of `wrapper` that is a function class element, or nullptr.
const XMLElement* function_child(const XMLElement& wrapper) {
  for (const XMLElement* c = wrapper.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    if (is_function_class(c->Name())) return c;
  }
  return nullptr;
}

void read_points(const Reader& reader, const XMLElement& e, Function& f) {
  f.x = reader.numbers(reader.require(e, "x"));
  f.y = reader.numbers(reader.require(e, "y"));
  if (f.x.size() != f.y.size()) {
    reader.fail(e, "x has " + std::to_string(f.x.size()) + " values but y has " + std::to_string(f.y.size()));
  }
  if (f.x.empty()) reader.fail(e, "no data points");
  for (std::size_t i = 1; i < f.x.size(); ++i) {
    if (!(f.x[i] > f.x[i - 1])) reader.fail(e, "x values are not increasing");
  }
}

}  // namespace

bool is_function_class(std::string_view tag) {
  return tag == "Constant" || ends_with(tag, "Function") || ends_with(tag, "Spline");
}

Function read_function(const Reader& reader, const XMLElement& e) {
  const std::string_view tag = e.Name();
  Function f;
  if (tag == "Constant") {
    f.type = FunctionType::constant;
    f.value = reader.number(reader.require(e, "value"));
    return f;
  }
  if (tag == "LinearFunction") {
    f.type = FunctionType::linear_function;
    f.coefficients = reader.numbers(reader.require(e, "coefficients"), 2);
    return f;
  }
  if (tag == "PolynomialFunction") {
    f.type = FunctionType::polynomial_function;
    f.coefficients = reader.numbers(reader.require(e, "coefficients"));
    if (f.coefficients.empty()) reader.fail(e, "no coefficients");
    return f;
  }
  if (tag == "MultiplierFunction") {
    const XMLElement& wrapper = reader.require(e, "function");
    const XMLElement* inner = function_child(wrapper);
    if (inner == nullptr) reader.fail(wrapper, "no function inside");
    f = read_function(reader, *inner);
    f.scale *= reader.number_or(e, "scale", 1.0);
    return f;
  }
  for (const auto& [name, type] : kSplines) {
    if (tag == name) {
      f.type = type;
      read_points(reader, e, f);
      return f;
    }
  }
  f.type = FunctionType::unsupported;
  f.class_name = std::string(tag);
  return f;
}

std::optional<Function> find_function(const Reader& reader, const XMLElement& owner, const char* property) {
  if (const XMLElement* wrapper = owner.FirstChildElement(property)) {
    const XMLElement* inner = function_child(*wrapper);
    if (inner == nullptr) return std::nullopt;
    return read_function(reader, *inner);
  }
  for (const XMLElement* c = owner.FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    const char* name = c->Attribute("name");
    if (is_function_class(c->Name()) && name != nullptr && std::string_view(name) == property) {
      return read_function(reader, *c);
    }
  }
  return std::nullopt;
}

}  // namespace msk::io::osim::detail
