// Look-ups of the OpenSim model type.
#include <io/osim_model.hpp>

#include <algorithm>

namespace msk::io::osim {

namespace {

template <typename T>
const T* by_name(const std::vector<T>& items, std::string_view name) {
  const auto it = std::find_if(items.begin(), items.end(), [&](const T& item) { return item.name == name; });
  return it == items.end() ? nullptr : &*it;
}

}  // namespace

Eigen::Matrix3d Body::inertia_matrix() const {
  Eigen::Matrix3d m;
  m << inertia[0], inertia[3], inertia[4],  //
      inertia[3], inertia[1], inertia[5],   //
      inertia[4], inertia[5], inertia[2];
  return m;
}

const Body* Model::find_body(std::string_view name) const {
  if (ground.name == name) return &ground;
  return by_name(bodies, name);
}

const Joint* Model::find_joint(std::string_view name) const { return by_name(joints, name); }

const Joint* Model::joint_of_child(std::string_view body) const {
  const auto it = std::find_if(joints.begin(), joints.end(), [&](const Joint& j) { return j.child_body == body; });
  return it == joints.end() ? nullptr : &*it;
}

const Coordinate* Model::find_coordinate(std::string_view name) const {
  for (const auto& j : joints) {
    if (const Coordinate* c = by_name(j.coordinates, name)) return c;
  }
  return nullptr;
}

const Joint* Model::joint_of_coordinate(std::string_view name) const {
  for (const auto& j : joints) {
    if (by_name(j.coordinates, name) != nullptr) return &j;
  }
  return nullptr;
}

const Marker* Model::find_marker(std::string_view name) const { return by_name(markers, name); }

const Muscle* Model::find_muscle(std::string_view name) const { return by_name(muscles, name); }

const WrapObject* Model::find_wrap_object(std::string_view name) const {
  if (const WrapObject* w = by_name(ground.wrap_objects, name)) return w;
  for (const auto& b : bodies) {
    if (const WrapObject* w = by_name(b.wrap_objects, name)) return w;
  }
  return nullptr;
}

std::size_t Model::coordinate_count() const {
  std::size_t n = 0;
  for (const auto& j : joints) n += j.coordinates.size();
  return n;
}

}  // namespace msk::io::osim
