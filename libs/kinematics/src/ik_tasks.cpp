#include <kinematics/ik_tasks.hpp>

#include <algorithm>

namespace msk::kinematics {
namespace {

std::optional<size_t> column_of(std::span<const std::string> names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return std::nullopt;
  return static_cast<size_t>(it - names.begin());
}

}  // namespace

IkTaskSet ik_tasks(const Multibody& mb, const io::IkSetup* setup, std::span<const std::string> trial_markers) {
  IkTaskSet out;
  const auto add_marker = [&](const std::string& name, double weight) {
    const auto m = mb.marker_index(name);
    const auto column = column_of(trial_markers, name);
    if (!m || !column) {
      out.left_out.push_back(name);
      return;
    }
    out.markers.push_back({*m, weight});
    out.trial_marker.push_back(*column);
  };
  if (!setup) {
    for (const auto& m : mb.markers()) add_marker(m.name, 1.0);
    return out;
  }
  for (const auto& t : setup->marker_tasks)
    if (t.apply)
      add_marker(t.name, t.weight);
    else
      out.left_out.push_back(t.name);
  for (const auto& t : setup->coordinate_tasks) {
    if (!t.apply) continue;
    const auto c = mb.coordinate_index(t.name);
    if (!c)
      throw KinematicsError("inverse kinematics: coordinate task '" + t.name + "' names no coordinate of the model");
    using V = io::IkCoordinateTask::ValueType;
    if (t.value_type == V::from_file)
      throw KinematicsError("inverse kinematics: coordinate task '" + t.name +
                            "' takes its values from a coordinate file, which is not read");
    out.coordinates.push_back(
        {*c, t.weight,
         t.value_type == V::manual_value ? t.value : mb.coordinates()[static_cast<size_t>(*c)].default_value});
  }
  return out;
}

}  // namespace msk::kinematics
