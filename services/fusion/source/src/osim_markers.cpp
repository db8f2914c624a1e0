// A coordinate trial played through an OpenSim model's kinematics (coordinate_markers.hpp).
#include <fusion/source/coordinate_markers.hpp>

#include <kinematics/forward.hpp>
#include <kinematics/multibody.hpp>

#include <cmath>
#include <stdexcept>

namespace msk::fusion::source {

CoordinateMarkers markers_from_osim_coordinates(const io::osim::Model& model, const io::CoordinateTrial& c,
                                                double rate_hz) {
  const std::string where = "coordinates '" + c.source + "': ";
  const Eigen::Index rows = c.row_count();
  const double rate = coordinate_trial_rate(c, rate_hz);
  const kinematics::Multibody mb(model);
  if (mb.markers().empty()) throw std::invalid_argument(where + "model '" + model.name + "' has no markers");

  CoordinateMarkers out;
  std::vector<std::pair<int, Eigen::Index>> columns;  // coordinate, column
  std::vector<bool> given(mb.coordinates().size(), false);
  for (size_t i = 0; i < c.names.size(); ++i) {
    const auto k = mb.coordinate_index(c.names[i]);
    if (k && !given[static_cast<size_t>(*k)]) {
      given[static_cast<size_t>(*k)] = true;
      columns.emplace_back(*k, static_cast<Eigen::Index>(i));
      out.mapping.used.push_back(c.names[i]);
    } else {
      out.mapping.ignored.push_back(c.names[i]);
    }
  }
  for (size_t k = 0; k < given.size(); ++k)
    if (!given[k]) out.mapping.at_rest.push_back(mb.coordinates()[k].name);
  if (columns.empty()) throw std::invalid_argument(where + "no column is a coordinate of model '" + model.name + "'");

  io::MarkerTrial& t = out.trial;
  const auto markers = static_cast<Eigen::Index>(mb.markers().size());
  t.resize(rows, markers);
  for (Eigen::Index m = 0; m < markers; ++m)
    t.marker_names[static_cast<size_t>(m)] = mb.markers()[static_cast<size_t>(m)].name;
  t.frame_rate_hz = rate;
  t.source = c.source;
  t.first_frame = 1;
  Eigen::VectorXd q = mb.default_coordinates();
  kinematics::MultibodyPose pose;
  for (Eigen::Index i = 0; i < rows; ++i) {
    t.times_s[static_cast<size_t>(i)] = c.times_s[static_cast<size_t>(i)];
    for (const auto& [k, col] : columns) {
      const double v = c.values(i, col);
      if (!std::isfinite(v))
        throw std::invalid_argument(where + "row " + std::to_string(i) + ": " + c.names[static_cast<size_t>(col)] +
                                    " is not finite");
      q[k] = v;
    }
    kinematics::pose_at(mb, q, pose);
    for (Eigen::Index m = 0; m < markers; ++m) {
      const auto& mk = mb.markers()[static_cast<size_t>(m)];
      t.set_position(i, m, kinematics::point_position(pose, mk.body, mk.location));
    }
  }
  return out;
}

}  // namespace msk::fusion::source
