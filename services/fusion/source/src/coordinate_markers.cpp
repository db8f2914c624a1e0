#include <fusion/source/coordinate_markers.hpp>

#include <model/kinematics.hpp>

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

namespace msk::fusion::source {

std::vector<VirtualMarker> virtual_markers(const model::PatientModel& model) {
  std::vector<VirtualMarker> out;
  std::set<std::string> taken;
  for (size_t r = 0; r < model.regions.size(); ++r) {
    const auto& landmarks = model.regions[r].landmarks;
    size_t motion = 0;
    for (const auto& l : landmarks) motion += l.motion_landmark ? 1 : 0;
    const bool all = motion < 3;
    for (const auto& l : landmarks) {
      if (!all && !l.motion_landmark) continue;
      if (!taken.insert(l.name).second) continue;
      out.push_back({.name = l.name, .region = r, .rest_position = l.position});
    }
  }
  return out;
}

double coordinate_trial_rate(const io::CoordinateTrial& c, double rate_hz) {
  const std::string where = "coordinates '" + c.source + "': ";
  const Eigen::Index rows = c.row_count();
  if (rows <= 0) throw std::invalid_argument(where + "no rows");
  if (c.times_s.size() != static_cast<size_t>(rows) || c.names.size() != static_cast<size_t>(c.column_count()))
    throw std::invalid_argument(where + "inconsistent times, names and values");
  for (Eigen::Index i = 1; i < rows; ++i)
    if (!(c.times_s[i] > c.times_s[i - 1]))
      throw std::invalid_argument(where + "time does not increase at row " + std::to_string(i));
  double rate = rate_hz;
  if (!(rate > 0)) {
    if (rows < 2) throw std::invalid_argument(where + "one row: the rate cannot be derived from the times (give one)");
    rate = static_cast<double>(rows - 1) / (c.times_s.back() - c.times_s.front());
  }
  if (!std::isfinite(rate) || rate <= 0) throw std::invalid_argument(where + "rate is not positive and finite");
  return rate;
}

CoordinateMarkers markers_from_coordinates(const model::PatientModel& model, const io::CoordinateTrial& c,
                                           double rate_hz) {
  const std::string where = "coordinates '" + c.source + "': ";
  const Eigen::Index rows = c.row_count();
  const double rate = coordinate_trial_rate(c, rate_hz);

  CoordinateMarkers out;
  // Which columns are model coordinates.
  std::set<std::string> model_coordinates;
  for (const auto& j : model.joints)
    for (const auto& k : j.coordinates) model_coordinates.insert(k.name);
  std::vector<std::pair<std::string, Eigen::Index>> columns;  // used columns, by name
  std::set<std::string> seen;
  for (size_t i = 0; i < c.names.size(); ++i) {
    if (model_coordinates.count(c.names[i]) && seen.insert(c.names[i]).second) {
      columns.emplace_back(c.names[i], static_cast<Eigen::Index>(i));
      out.mapping.used.push_back(c.names[i]);
    } else {
      out.mapping.ignored.push_back(c.names[i]);
    }
  }
  for (const auto& name : model_coordinates)
    if (!seen.count(name)) out.mapping.at_rest.push_back(name);
  if (columns.empty())
    throw std::invalid_argument(where + "no column is a coordinate of model '" + model.subject + "'");

  out.markers = virtual_markers(model);
  if (out.markers.empty()) throw std::invalid_argument(where + "model '" + model.subject + "' has no landmarks");
  const auto markers = static_cast<Eigen::Index>(out.markers.size());
  io::MarkerTrial& t = out.trial;
  t.resize(rows, markers);
  for (Eigen::Index m = 0; m < markers; ++m) t.marker_names[m] = out.markers[m].name;
  t.frame_rate_hz = rate;
  t.source = c.source;
  t.first_frame = 1;
  std::map<std::string, double> q;
  for (Eigen::Index i = 0; i < rows; ++i) {
    t.times_s[i] = c.times_s[i];
    for (const auto& [name, col] : columns) {
      const double v = c.values(i, col);
      if (!std::isfinite(v))
        throw std::invalid_argument(where + "row " + std::to_string(i) + ": " + name + " is not finite");
      q[name] = v;
    }
    const auto motions = model::region_motions(model, q);
    for (Eigen::Index m = 0; m < markers; ++m) {
      const auto& vm = out.markers[m];
      t.set_position(i, m, motions[vm.region] * vm.rest_position);
    }
  }
  return out;
}

}  // namespace msk::fusion::source
