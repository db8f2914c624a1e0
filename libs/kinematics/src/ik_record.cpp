#include <kinematics/ik_record.hpp>

namespace msk::kinematics {

void IkRecord::add(double time_s, const InverseKinematicsFrame& frame) {
  times_.push_back(time_s);
  q_.push_back(frame.q);
  errors_.push_back({frame.total_squared_error, frame.rms, frame.max});
}

io::CoordinateTrial IkRecord::motion() const {
  io::CoordinateTrial t;
  t.name = "Coordinates";
  for (const auto& c : multibody_.coordinates()) {
    t.names.push_back(c.name);
    t.translational.push_back(c.motion_type == io::osim::MotionType::translational ? 1 : 0);
  }
  t.times_s = times_;
  t.values.resize(static_cast<Eigen::Index>(times_.size()), static_cast<Eigen::Index>(t.names.size()));
  for (size_t f = 0; f < q_.size(); ++f) t.values.row(static_cast<Eigen::Index>(f)) = q_[f].transpose();
  return t;
}

io::CoordinateTrial IkRecord::marker_errors() const {
  io::CoordinateTrial t;
  t.name = "marker errors";
  t.names = {"total_squared_error", "marker_error_RMS", "marker_error_max"};
  t.translational.assign(3, 1);  // lengths: never converted
  t.times_s = times_;
  t.values.resize(static_cast<Eigen::Index>(times_.size()), 3);
  for (size_t f = 0; f < errors_.size(); ++f)
    for (Eigen::Index k = 0; k < 3; ++k) t.values(static_cast<Eigen::Index>(f), k) = errors_[f][static_cast<size_t>(k)];
  return t;
}

}  // namespace msk::kinematics
