// Every muscle of an OpenSim model as a line-of-action muscle of the patient model (no surface):
// its path points and conditional points as they are, its moving path points at the pose, its
// wrap objects as obstacles.
#include "osim_source.hpp"

#include <atlas/osim_patient.hpp>
#include <kinematics/function.hpp>
#include <model/errors.hpp>

namespace msk::atlas::detail {
namespace {

using model::ModelError;

// A MovingPathPoint's location at the pose: each coordinate's function at its value (an axis
// without a function keeps the location's own, 0 in 4.x).
Eigen::Vector3d moving_location(const io::osim::PathPoint& p, const std::map<std::string, double>& values,
                                const std::string& muscle) {
  Eigen::Vector3d x = p.location;
  for (int k = 0; k < 3; ++k) {
    if (!p.location_functions[size_t(k)]) continue;
    const auto v = values.find(p.moving_coordinates[size_t(k)]);
    if (v == values.end())
      throw ModelError("osim muscle '" + muscle + "': point '" + p.name + "' moves with unknown coordinate '" +
                       p.moving_coordinates[size_t(k)] + "'");
    x[k] = kinematics::Function(*p.location_functions[size_t(k)]).value(v->second);
  }
  return x;
}

}  // namespace

std::vector<model::Muscle> osim_line_muscles(const io::OsimModel& osim, const OsimFrames& frames,
                                             const std::map<std::string, double>& values,
                                             std::vector<std::string>& warnings) {
  std::vector<model::Muscle> out;
  for (const auto& m : osim.muscles) {
    if (m.path_points.size() < 2) {
      warnings.push_back("osim muscle '" + m.name + "' has fewer than two path points: left out");
      continue;
    }
    model::LineOfAction line{.name = m.name};
    for (const auto& p : m.path_points) {
      model::PathPoint point{.region = p.body, .position = frames.point(p.body, p.location)};
      if (p.type == io::osim::PathPointType::moving_path_point) {
        point.position = frames.point(p.body, moving_location(p, values, m.name));
        warnings.push_back("osim muscle '" + m.name + "': moving point '" + p.name + "' fixed where the pose puts it");
      } else if (p.type == io::osim::PathPointType::conditional_path_point) {
        point.coordinate = p.coordinate;
        point.range_min = p.range[0];
        point.range_max = p.range[1];
      }
      line.points.push_back(std::move(point));
    }
    model::Muscle muscle{
        .name = m.name, .origin_region = m.path_points.front().body, .insertion_region = m.path_points.back().body};
    for (const auto& w : m.path_wraps) {
      try {
        auto obstacles = osim_wrap_obstacles(osim, frames, m.name, w.wrap_object);
        line.obstacles.push_back(w.wrap_object);
        for (auto& o : obstacles) muscle.obstacles.push_back(std::move(o));
      } catch (const ModelError& e) {
        warnings.push_back(std::string(e.what()) + ": muscle '" + m.name + "' does not wrap it");
      }
    }
    muscle.lines.push_back(std::move(line));
    out.push_back(std::move(muscle));
  }
  return out;
}

}  // namespace msk::atlas::detail
