#include <wrapping/moment_arms.hpp>

#include <model/kinematics.hpp>

#include <stdexcept>

namespace msk::wrapping {
namespace {

// Per region: whether it is `child` or below it (its parent chain reaches `child`).
std::vector<bool> subtree(const model::PatientModel& m, size_t child) {
  std::vector<bool> out(m.regions.size(), false);
  for (size_t r = 0; r < m.regions.size(); ++r) {
    size_t at = r;
    for (size_t steps = 0; steps <= m.regions.size(); ++steps) {
      if (at == child) {
        out[r] = true;
        break;
      }
      const std::string& parent = m.regions[at].parent;
      if (parent.empty()) break;
      at = m.required_region_index(parent, "moment arms: the parent of region " + m.regions[at].name);
    }
  }
  return out;
}

}  // namespace

MomentArmSolver::MomentArmSolver(const model::PatientModel& model) : model_(&model) {
  for (size_t j = 0; j < model.joints.size(); ++j) {
    const auto& joint = model.joints[j];
    if (joint.parent_region.empty()) continue;  // to the ground: not between two regions
    const size_t parent = model.required_region_index(joint.parent_region, "moment arms: joint " + joint.name);
    const auto moves = subtree(model, model.required_region_index(joint.child_region, "moment arms: joint " + joint.name));
    for (size_t k = 0; k < joint.coordinates.size(); ++k) {
      names_.push_back(joint.coordinates[k].name);
      axes_.push_back({.joint = j, .index = k, .parent = parent, .moves = moves});
    }
  }
}

std::vector<bool> MomentArmSolver::crossed(const LinePath& path) const {
  std::vector<bool> out(axes_.size(), false);
  for (size_t a = 0; a < axes_.size(); ++a) {
    bool below = false, above = false;
    for (const size_t r : path.point_regions) (axes_[a].moves[r] ? below : above) = true;
    out[a] = below && above;
  }
  return out;
}

std::vector<double> MomentArmSolver::moment_arms(const LinePath& path, const std::vector<model::Pose>& motions,
                                                 const std::map<std::string, double>& coordinates) const {
  return moment_arms(path, motions, coordinates, crossed(path));
}

std::vector<double> MomentArmSolver::moment_arms(const LinePath& path, const std::vector<model::Pose>& motions,
                                                 const std::map<std::string, double>& coordinates,
                                                 const std::vector<bool>& across) const {
  std::vector<double> out(axes_.size(), 0.0);
  for (size_t a = 0; a < axes_.size(); ++a) {
    if (!across[a]) continue;
    const Axis& axis = axes_[a];
    const auto [omega, centre] = axis_at(a, motions, coordinates);
    const auto velocity = [&](size_t i) -> Eigen::Vector3d {
      if (!axis.moves[path.point_regions[i]]) return Eigen::Vector3d::Zero();
      return omega.cross(path.points[i] - centre);
    };
    double dl = 0;
    for (size_t i = 0; i + 1 < path.points.size(); ++i) {
      const Eigen::Vector3d d = path.points[i + 1] - path.points[i];
      const double n = d.norm();
      if (n > 0) dl += d.dot(velocity(i + 1) - velocity(i)) / n;
    }
    out[a] = -dl;
  }
  return out;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> MomentArmSolver::axis_at(
    size_t a, const std::vector<model::Pose>& motions, const std::map<std::string, double>& coordinates) const {
  const Axis& axis = axes_[a];
  const model::Joint& joint = model_->joints[axis.joint];
  std::vector<double> q;
  for (const auto& c : joint.coordinates) {
    const auto it = coordinates.find(c.name);
    q.push_back(it != coordinates.end() ? it->second : c.rest_value);
  }
  const model::Pose& parent = motions[axis.parent];
  return {parent.rotation * model::coordinate_axis(joint, q, axis.index), parent * joint.centre};
}

void MomentArmSolver::advance(size_t a, double h, std::vector<model::Pose>& motions,
                              std::map<std::string, double>& coordinates) const {
  const auto [omega, centre] = axis_at(a, motions, coordinates);
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(h * omega.norm(), omega.normalized()));
  const model::Pose about{turn, centre - turn * centre};
  for (size_t r = 0; r < motions.size() && r < axes_[a].moves.size(); ++r)
    if (axes_[a].moves[r]) motions[r] = about * motions[r];
  const auto& c = model_->joints[axes_[a].joint].coordinates[axes_[a].index];
  const auto it = coordinates.find(c.name);
  coordinates[c.name] = (it != coordinates.end() ? it->second : c.rest_value) + h;
}

}  // namespace msk::wrapping
