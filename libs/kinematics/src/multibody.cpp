#include <kinematics/multibody.hpp>

#include <algorithm>
#include <map>

namespace msk::kinematics {
namespace {

using Vec3 = Eigen::Vector3d;

Eigen::Isometry3d frame(const Vec3& location, const Vec3& orientation) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = io::osim::rotation_xyz(orientation);
  t.translation() = location;
  return t;
}

}  // namespace

std::vector<OsimJointAxis> osim_joint_axes(const io::osim::Joint& j) {
  const std::string where = "osim joint '" + j.name + "' (" + j.type + ")";
  const auto coordinate = [&](size_t i) {
    if (i >= j.coordinates.size())
      throw KinematicsError(where + ": has " + std::to_string(j.coordinates.size()) + " coordinates, needs " +
                            std::to_string(i + 1));
    return j.coordinates[i].name;
  };
  const io::osim::Function identity{.type = io::osim::FunctionType::linear_function, .coefficients = {1.0, 0.0}};
  const auto rot = [&](size_t i, const Vec3& a) { return OsimJointAxis{true, a, coordinate(i), identity}; };
  const auto trans = [&](size_t i, const Vec3& a) { return OsimJointAxis{false, a, coordinate(i), identity}; };
  const Vec3 x = Vec3::UnitX(), y = Vec3::UnitY(), z = Vec3::UnitZ();
  if (j.type == "WeldJoint") return {};
  if (j.type == "PinJoint") return {rot(0, z)};
  if (j.type == "SliderJoint") return {trans(0, x)};
  if (j.type == "UniversalJoint") return {rot(0, x), rot(1, y)};
  if (j.type == "BallJoint" || j.type == "GimbalJoint") return {rot(0, x), rot(1, y), rot(2, z)};
  if (j.type == "PlanarJoint") return {rot(0, z), trans(1, x), trans(2, y)};
  if (j.type == "FreeJoint") return {rot(0, x), rot(1, y), rot(2, z), trans(3, x), trans(4, y), trans(5, z)};
  if (j.type != "CustomJoint")
    throw KinematicsError(where +
                          ": unsupported joint class (Custom, Pin, Weld, Ball, Gimbal, Universal, Free, "
                          "Slider and Planar joints are)");
  std::vector<OsimJointAxis> out;
  for (size_t i = 0; i < 6; ++i) {
    const auto& t = j.spatial_transform[i];
    const std::string name = i < 3 ? "rotation" + std::to_string(i + 1) : "translation" + std::to_string(i - 2);
    if (t.coordinates.size() > 1)
      throw KinematicsError(where + ": " + name + " is driven by " + std::to_string(t.coordinates.size()) +
                            " coordinates (one is supported)");
    if (t.function.type == io::osim::FunctionType::unsupported)
      throw KinematicsError(where + ": " + name + " has an unsupported function class '" + t.function.class_name + "'");
    if (t.axis.norm() < 1e-12) throw KinematicsError(where + ": " + name + " has a zero axis");
    out.push_back({i < 3, t.axis.normalized(), t.coordinates.empty() ? std::string() : t.coordinates[0], t.function});
  }
  return out;
}

Multibody::Multibody(const io::osim::Model& model) {
  std::map<std::string, int, std::less<>> index{{model.ground.name, -1}};
  // Parents first: repeatedly take the joints whose parent is placed.
  std::vector<const io::osim::Joint*> left;
  for (const auto& j : model.joints) left.push_back(&j);
  while (!left.empty()) {
    const auto before = left.size();
    for (auto it = left.begin(); it != left.end();) {
      const io::osim::Joint& j = **it;
      const auto parent = index.find(j.parent_body);
      if (parent == index.end()) {
        ++it;
        continue;
      }
      if (j.reverse) throw KinematicsError("osim joint '" + j.name + "': reversed joints are not supported");
      if (index.contains(j.child_body))
        throw KinematicsError("osim joint '" + j.name + "': body '" + j.child_body + "' has a second parent joint");
      const int body = static_cast<int>(bodies_.size());
      MultibodyBody b{.name = j.child_body,
                      .joint = j.name,
                      .parent = parent->second,
                      .in_parent = frame(j.location_in_parent, j.orientation_in_parent),
                      .child_inverse = frame(j.location_in_child, j.orientation_in_child).inverse()};
      for (const auto& c : j.coordinates)
        coordinates_.push_back({.name = c.name,
                                .motion_type = c.motion_type,
                                .default_value = c.default_value,
                                .range_min = c.range[0],
                                .range_max = c.range[1],
                                .clamped = c.clamped,
                                .locked = c.locked,
                                .body = body});
      for (const auto& a : osim_joint_axes(j)) {
        JointAxis axis{a.rotation, a.direction, -1, {}};
        try {
          axis.function = Function(a.function);
        } catch (const KinematicsError& e) {
          throw KinematicsError("osim joint '" + j.name + "': " + e.what());
        }
        if (!a.coordinate.empty()) {
          const auto c = std::find_if(coordinates_.begin(), coordinates_.end(),
                                      [&](const auto& x) { return x.name == a.coordinate; });
          if (c == coordinates_.end())
            throw KinematicsError("osim joint '" + j.name + "': an axis names coordinate '" + a.coordinate +
                                  "', which no joint has");
          axis.coordinate = static_cast<int>(c - coordinates_.begin());
        }
        b.axes.push_back(std::move(axis));
      }
      // Rotations before translations, each kind in its order.
      std::stable_partition(b.axes.begin(), b.axes.end(), [](const JointAxis& a) { return a.rotation; });
      bodies_.push_back(std::move(b));
      index.emplace(j.child_body, body);
      it = left.erase(it);
    }
    if (left.size() == before)
      throw KinematicsError("osim joint '" + left.front()->name + "': its parent body '" + left.front()->parent_body +
                            "' is not connected to the ground (or the joints form a cycle)");
  }
  for (const auto& b : model.bodies)
    if (!index.contains(b.name)) throw KinematicsError("osim body '" + b.name + "': no joint connects it to the model");
  for (const auto& m : model.markers) {
    const auto body = index.find(m.body);
    if (body == index.end())
      throw KinematicsError("osim marker '" + m.name + "': its body '" + m.body + "' is not in the model");
    markers_.push_back({m.name, body->second, m.location});
  }
  add_couplings(model);
}

void Multibody::add_couplings(const io::osim::Model& model) {
  coupling_of_.assign(coordinates_.size(), -1);
  for (const auto& c : model.constraints) {
    if (!c.enforced) continue;
    const std::string what = "osim constraint '" + c.name + "' (" + c.class_name + ")";
    if (c.class_name != "CoordinateCouplerConstraint")
      throw KinematicsError(what + ": only coordinate couplers are supported");
    if (c.independent_coordinates.size() != 1)
      throw KinematicsError(what + ": " + std::to_string(c.independent_coordinates.size()) +
                            " independent coordinates; one is supported");
    const auto dependent = coordinate_index(c.dependent_coordinate);
    const auto independent = coordinate_index(c.independent_coordinates[0]);
    if (!dependent || !independent)
      throw KinematicsError(what + ": coordinate '" +
                            (dependent ? c.independent_coordinates[0] : c.dependent_coordinate) +
                            "' is not in the model");
    if (coupling_of_[static_cast<size_t>(*dependent)] >= 0 || coupling_of_[static_cast<size_t>(*independent)] >= 0 ||
        *dependent == *independent)
      throw KinematicsError(what + ": '" + c.dependent_coordinate + "' or '" + c.independent_coordinates[0] +
                            "' is already coupled");
    CoordinateCoupling k{.name = c.name, .dependent = *dependent, .independent = *independent, .scale = c.scale_factor};
    try {
      k.function = Function(c.function);
    } catch (const KinematicsError& e) {
      throw KinematicsError(what + ": " + e.what());
    }
    coupling_of_[static_cast<size_t>(*dependent)] = static_cast<int>(couplings_.size());
    couplings_.push_back(std::move(k));
  }
  // An independent coordinate that another coupler makes dependent would need an order.
  for (const auto& k : couplings_)
    if (coupling_of_[static_cast<size_t>(k.independent)] >= 0)
      throw KinematicsError("osim constraint '" + k.name + "': its independent coordinate '" +
                            coordinates_[static_cast<size_t>(k.independent)].name + "' is itself coupled");
}

void Multibody::apply_couplings(Eigen::VectorXd& q) const {
  for (const auto& k : couplings_) q[k.dependent] = k.scale * k.function.value(q[k.independent]);
}

Eigen::VectorXd Multibody::default_coordinates() const {
  Eigen::VectorXd q(static_cast<Eigen::Index>(coordinates_.size()));
  for (size_t i = 0; i < coordinates_.size(); ++i) q[static_cast<Eigen::Index>(i)] = coordinates_[i].default_value;
  return q;
}

namespace {
template <class V>
std::optional<int> find_named(const V& items, std::string_view name) {
  for (size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}
}  // namespace

std::optional<int> Multibody::coordinate_index(std::string_view name) const { return find_named(coordinates_, name); }
std::optional<int> Multibody::marker_index(std::string_view name) const { return find_named(markers_, name); }
std::optional<int> Multibody::body_index(std::string_view name) const { return find_named(bodies_, name); }

}  // namespace msk::kinematics
