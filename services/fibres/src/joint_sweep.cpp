// Kinematic-mode joint sweeps: lengths and tendon-excursion moment arms per fibre.
#include <fibres/joint_sweep.hpp>
#include <fibres/moment_arm.hpp>

#include <model/kinematics.hpp>

#include <cmath>
#include <stdexcept>

namespace msk::fibres {

SweepPoses sweep_poses(const io::CoordinateTrial& trial) {
  SweepPoses out(trial.times_s.size());
  for (size_t r = 0; r < out.size(); ++r)
    for (size_t c = 0; c < trial.names.size(); ++c)
      out[r][trial.names[c]] = trial.values(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  return out;
}

MuscleSweep sweep_muscle(const model::PatientModel& model, const model::Muscle& muscle, const FibreFrame& fibres,
                         double a, const SweepPoses& poses, const std::string& coordinate) {
  const size_t origin = model.required_region_index(muscle.origin_region, "sweep: muscle " + muscle.name);
  const size_t insertion = model.required_region_index(muscle.insertion_region, "sweep: muscle " + muscle.name);
  const KinematicFibres blend(fibres, a);
  MuscleSweep out{.muscle = muscle.name, .coordinate = coordinate};
  out.lengths_m.resize(static_cast<Eigen::Index>(poses.size()), fibres.fibres);
  FibreFrame frame;
  for (size_t p = 0; p < poses.size(); ++p) {
    const auto it = poses[p].find(coordinate);
    if (it == poses[p].end())
      throw std::invalid_argument("sweep: pose " + std::to_string(p) + " has no coordinate '" + coordinate + "'");
    out.angles_rad.push_back(it->second);
    const auto motions = model::region_motions(model, poses[p]);
    blend.evaluate(motions[origin], motions[insertion], frame);
    for (int f = 0; f < frame.fibres; ++f)
      out.lengths_m(static_cast<Eigen::Index>(p), f) = frame.lengths[static_cast<size_t>(f)];
  }
  out.moment_arms_m.resize(out.lengths_m.rows(), out.lengths_m.cols());
  for (Eigen::Index f = 0; f < out.lengths_m.cols(); ++f) {
    const Eigen::VectorXd column = out.lengths_m.col(f);
    const auto arms = moment_arms(out.angles_rad, std::vector<double>(column.data(), column.data() + column.size()));
    for (size_t p = 0; p < arms.size(); ++p) out.moment_arms_m(static_cast<Eigen::Index>(p), f) = arms[p];
  }
  return out;
}

MomentArmSummary summarise(const MuscleSweep& sweep) {
  if (sweep.moment_arms_m.size() == 0)
    throw std::invalid_argument("summarise: the sweep of " + sweep.muscle + " is empty");
  const Eigen::VectorXd per_fibre = sweep.moment_arms_m.colwise().mean().transpose();
  const double mean = per_fibre.mean();
  const double sd =
      per_fibre.size() > 1
          ? std::sqrt((per_fibre.array() - mean).square().sum() / static_cast<double>(per_fibre.size() - 1))
          : 0.0;
  return {sweep.moment_arms_m.minCoeff(), sweep.moment_arms_m.maxCoeff(), mean, sd};
}

}  // namespace msk::fibres
