#include "embedded_sweep.hpp"

#include <model/kinematics.hpp>
#include <wrapping/deformation.hpp>
#include <wrapping/lines.hpp>
#include <wrapping/moment_arms.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace msk::fibres::sweep {
namespace {

std::vector<std::vector<Eigen::Vector3d>> points_of(const wrapping::MuscleLines& lines) {
  if (!lines.error.empty()) throw std::invalid_argument(lines.error);
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (const auto& l : lines.lines) out.push_back(l.points);
  return out;
}

size_t index_of(const std::vector<std::string>& names, const std::string& name, const std::string& what) {
  const auto at = std::find(names.begin(), names.end(), name);
  if (at == names.end()) throw std::invalid_argument(name + " is not " + what);
  return static_cast<size_t>(at - names.begin());
}

// The muscle's fibres at one frame: its lines solved (remembering the wrap sides when the sweep
// moves on, not for a look aside), its surface deformed along them, its fibres on it.
struct MuscleAtPose {
  const model::PatientModel& model;
  size_t muscle, origin, insertion;
  wrapping::LineOfActionSolver lines;
  wrapping::MuscleDeformer deformer;
  const SurfaceBinding& binding;
  FibreFrame fibres;

  const std::vector<double>& lengths(const std::vector<model::Pose>& motions, const std::map<std::string, double>& q,
                                     bool remember) {
    const auto current = points_of(lines.solve_muscle(muscle, motions, q, remember));
    binding.evaluate(deformer.deform(current, motions[origin], motions[insertion]).vertices, fibres);
    return fibres.lengths;
  }
};

std::vector<std::vector<Eigen::Vector3d>> rest_lines(const model::PatientModel& m, size_t muscle) {
  wrapping::LineOfActionSolver rest(m);
  return points_of(rest.solve(std::vector<model::Pose>(m.regions.size()), {})[muscle]);
}

}  // namespace

EmbeddedSweep embedded_sweep(const model::PatientModel& model, const model::Muscle& muscle, const FibreSet& set,
                             const SweepPoses& poses, const std::string& coordinate) {
  const auto* part = model.find_mesh(muscle.mesh_part);
  if (!part) throw std::invalid_argument("muscle " + muscle.name + " has no surface '" + muscle.mesh_part + "'");
  std::vector<std::string> muscles;
  for (const auto& mu : model.muscles) muscles.push_back(mu.name);
  const size_t k = index_of(muscles, muscle.name, "a muscle of the model");
  const wrapping::MomentArmSolver arms(model);
  const size_t a = index_of(arms.coordinates(), coordinate, "a coordinate of a joint between two regions");
  MuscleAtPose at{
      .model = model,
      .muscle = k,
      .origin = model.required_region_index(muscle.origin_region, "muscle " + muscle.name),
      .insertion = model.required_region_index(muscle.insertion_region, "muscle " + muscle.name),
      .lines = wrapping::LineOfActionSolver(model),
      .deformer = wrapping::MuscleDeformer(part->mesh, rest_lines(model, k), muscle.origin_area, muscle.insertion_area),
      .binding = set.binding,
      .fibres = {}};
  EmbeddedSweep out{
      {.muscle = muscle.name, .coordinate = coordinate, .angles_rad = {}, .lengths_m = {}, .moment_arms_m = {}}, 0};
  const auto n = static_cast<Eigen::Index>(set.fibres.size());
  out.lengths_m.resize(static_cast<Eigen::Index>(poses.size()), n);
  out.moment_arms_m.resize(static_cast<Eigen::Index>(poses.size()), n);
  constexpr double h = 1e-3;  // rad: small against the sweep, large against the solver's noise
  for (size_t p = 0; p < poses.size(); ++p) {
    const auto& q = poses[p];
    if (!q.count(coordinate)) throw std::invalid_argument("pose " + std::to_string(p) + " has no " + coordinate);
    out.angles_rad.push_back(q.at(coordinate));
    const auto motions = model::region_motions(model, q);
    const auto row = static_cast<Eigen::Index>(p);
    const std::vector<double> l = at.lengths(motions, q, true);  // a copy: the looks aside reuse the frame
    for (Eigen::Index f = 0; f < n; ++f) out.lengths_m(row, f) = l[static_cast<size_t>(f)];
    std::array<std::vector<double>, 2> moved;
    for (int side = 0; side < 2; ++side) {
      auto m = motions;
      auto c = q;
      arms.advance(a, side == 0 ? h : -h, m, c);
      moved[size_t(side)] = at.lengths(m, c, false);
    }
    for (Eigen::Index f = 0; f < n; ++f) {
      const auto i = static_cast<size_t>(f);
      const double ahead = (moved[0][i] - l[i]) / h, behind = (l[i] - moved[1][i]) / h;
      // Where the deformed surface steps between q-h and q+h (a wrap taking over from another,
      // say) the derivative is the one-sided one away from the step: the smaller slope.
      const bool step = std::abs(ahead - behind) > 0.1 * std::max({std::abs(ahead), std::abs(behind), 1e-3});
      if (step) ++out.steps;
      out.moment_arms_m(row, f) =
          -(step ? (std::abs(ahead) < std::abs(behind) ? ahead : behind) : (ahead + behind) / 2);
    }
  }
  return out;
}

}  // namespace msk::fibres::sweep
