// What the .osim writer refuses: references to missing bodies, coordinates or wrap objects,
// repeated names, unsupported functions.
#include "osim_write_internal.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace msk::io::osim::detail {

namespace {

[[noreturn]] void refuse(const std::string& reason) { throw std::invalid_argument("write_osim: " + reason); }

void unique(std::set<std::string>& seen, const std::string& name, const char* what) {
  if (name.empty()) refuse(std::string("a ") + what + " has no name");
  if (!seen.insert(name).second) refuse(std::string("duplicate ") + what + " name '" + name + "'");
}

void check_function(const Function& f, const std::string& where) {
  if (f.type == FunctionType::unsupported) refuse(where + ": unsupported function class '" + f.class_name + "'");
  if (f.x.size() != f.y.size()) refuse(where + ": function x and y sizes differ");
}

void check_body(const Model& model, const std::string& body, const std::string& where) {
  if (model.find_body(body) == nullptr) refuse(where + " names unknown body '" + body + "'");
}

void check_coordinate(const Model& model, const std::string& coordinate, const std::string& where) {
  if (model.find_coordinate(coordinate) == nullptr) refuse(where + " names unknown coordinate '" + coordinate + "'");
}

void check_point(const Model& model, const PathPoint& p, const std::string& where) {
  check_body(model, p.body, where);
  if (p.type == PathPointType::conditional_path_point) check_coordinate(model, p.coordinate, where);
  if (p.type != PathPointType::moving_path_point) return;
  bool any = false;
  for (std::size_t k = 0; k < 3; ++k) {
    if (!p.moving_coordinates[k].empty()) {
      check_coordinate(model, p.moving_coordinates[k], where);
      any = true;
    }
    if (p.location_functions[k]) check_function(*p.location_functions[k], where);
    if (p.location_functions[k] && p.moving_coordinates[k].empty())
      refuse(where + ": a location function has no coordinate");
  }
  if (!any) refuse(where + ": moving path point without coordinates");
}

void check_joint(const Model& model, const Joint& j) {
  const std::string where = "joint '" + j.name + "'";
  check_body(model, j.parent_body, where);
  check_body(model, j.child_body, where);
  if (j.child_body == model.ground.name) refuse(where + " has the ground as its child");
  if (j.child_body == j.parent_body) refuse(where + " connects a body to itself");
  if (j.type.empty() || j.type.find_first_of(" <>&\"'/") != std::string::npos) refuse(where + " has no valid class");
  if (j.type != "CustomJoint") return;
  for (const auto& axis : j.spatial_transform) {
    check_function(axis.function, where);
    for (const auto& c : axis.coordinates) {
      const bool own =
          std::any_of(j.coordinates.begin(), j.coordinates.end(), [&](const Coordinate& k) { return k.name == c; });
      if (!own) refuse(where + ": a transform axis names coordinate '" + c + "' the joint does not have");
    }
  }
}

void check_muscle(const Model& model, const Muscle& m) {
  for (const auto& p : m.path_points) check_point(model, p, "muscle '" + m.name + "' point '" + p.name + "'");
  for (const auto& w : m.path_wraps) {
    if (model.find_wrap_object(w.wrap_object) == nullptr) {
      refuse("muscle '" + m.name + "' wraps over unknown wrap object '" + w.wrap_object + "'");
    }
  }
}

}  // namespace

void check_writable(const Model& model) {
  if (model.ground.name.empty()) refuse("the ground has no name");
  std::set<std::string> bodies{model.ground.name};
  for (const auto& b : model.bodies) unique(bodies, b.name, "body");
  std::set<std::string> joints;
  std::set<std::string> coordinates;
  for (const auto& j : model.joints) {
    unique(joints, j.name, "joint");
    for (const auto& c : j.coordinates) unique(coordinates, c.name, "coordinate");
    check_joint(model, j);
  }
  std::set<std::string> markers;
  for (const auto& m : model.markers) {
    unique(markers, m.name, "marker");
    check_body(model, m.body, "marker '" + m.name + "'");
  }
  std::set<std::string> muscles;
  for (const auto& m : model.muscles) {
    unique(muscles, m.name, "muscle");
    check_muscle(model, m);
  }
  for (const auto& c : model.constraints)
    if (c.class_name != "CoordinateCouplerConstraint")
      refuse("constraint '" + c.name + "': cannot write constraint class '" + c.class_name + "'");
}

}  // namespace msk::io::osim::detail
