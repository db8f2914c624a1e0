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

IkTaskSet ik_tasks(const Multibody& mb, const io::IkSetup* setup, std::span<const std::string> trial_markers,
                   const io::CoordinateTrial* coordinate_file) {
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
    Eigen::Index column = -1;
    double value = t.value_type == V::manual_value ? t.value : mb.coordinates()[static_cast<size_t>(*c)].default_value;
    if (t.value_type == V::from_file) {
      if (!coordinate_file || coordinate_file->row_count() == 0)
        throw KinematicsError("inverse kinematics: coordinate task '" + t.name +
                              "' takes its values from a coordinate file, and none with rows is given");
      const auto at = coordinate_file->column_index(t.name);
      if (!at)
        throw KinematicsError("inverse kinematics: coordinate task '" + t.name + "': the coordinate file " +
                              coordinate_file->source + " has no column of that name");
      column = *at;
      value = coordinate_file->values(0, column);
    }
    out.coordinates.push_back({*c, t.weight, value});
    out.file_column.push_back(column);
  }
  return out;
}

double coordinate_file_value(const io::CoordinateTrial& file, Eigen::Index column, double t) {
  const auto& times = file.times_s;
  const auto last = static_cast<Eigen::Index>(times.size()) - 1;
  if (t <= times.front()) return file.values(0, column);
  if (t >= times.back()) return file.values(last, column);
  const auto after = static_cast<Eigen::Index>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
  const double t0 = times[static_cast<size_t>(after - 1)], t1 = times[static_cast<size_t>(after)];
  const double a = t1 > t0 ? (t - t0) / (t1 - t0) : 0;
  return (1 - a) * file.values(after - 1, column) + a * file.values(after, column);
}

}  // namespace msk::kinematics
