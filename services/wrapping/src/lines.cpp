#include <wrapping/lines.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace msk::wrapping {

LineOfActionSolver::LineOfActionSolver(const model::PatientModel& model, const WrapOptions& options)
    : model_(&model), options_(options) {
  for (size_t i = 0; i < model.regions.size(); ++i) region_[model.regions[i].name] = i;
  for (const auto& m : model.muscles) {
    for (const auto& line : m.lines) {
      for (const auto& p : line.points)
        if (!region_.count(p.region))
          throw std::invalid_argument("muscle " + m.name + " line " + line.name + ": region " + p.region +
                                      " is not in the model");
      for (const auto& name : line.obstacles) {
        const auto it =
            std::find_if(m.obstacles.begin(), m.obstacles.end(), [&](const auto& o) { return o.name == name; });
        if (it == m.obstacles.end())
          throw std::invalid_argument("muscle " + m.name + " line " + line.name + ": no obstacle " + name);
        if (!region_.count(it->region))
          throw std::invalid_argument("muscle " + m.name + " obstacle " + name + ": region " + it->region +
                                      " is not in the model");
      }
    }
  }
}

const std::vector<MuscleLines>& LineOfActionSolver::solve(const std::vector<model::Pose>& motions,
                                                          const std::map<std::string, double>& coordinates) {
  if (motions.size() != model_->regions.size())
    throw std::invalid_argument("lines of action: " + std::to_string(motions.size()) + " region motions for " +
                                std::to_string(model_->regions.size()) + " regions");
  out_.resize(model_->muscles.size());
  for (size_t m = 0; m < model_->muscles.size(); ++m) out_[m] = solve_muscle(m, motions, coordinates);
  return out_;
}

MuscleLines LineOfActionSolver::solve_muscle(size_t m, const std::vector<model::Pose>& motions,
                                             const std::map<std::string, double>& coordinates, bool remember) {
  const auto& muscle = model_->muscles[m];
  MuscleLines out{.muscle = muscle.name};
  try {
    for (size_t l = 0; l < muscle.lines.size(); ++l) {
      const auto& line = muscle.lines[l];
      std::vector<Eigen::Vector3d> points;
      std::vector<size_t> regions;
      for (const auto& p : line.points) {
        if (!p.coordinate.empty()) {
          const auto q = coordinates.find(p.coordinate);
          // A coordinate that is unknown or not finite leaves its conditional point inactive.
          if (q == coordinates.end() || !(q->second >= p.range_min && q->second <= p.range_max)) continue;
        }
        const model::Pose& motion = motions[region_.at(p.region)];
        if (!motion.translation.allFinite() || !motion.rotation.coeffs().allFinite())
          throw std::invalid_argument("the pose of region " + p.region + " is not finite");
        points.push_back(motion * p.position);
        regions.push_back(region_.at(p.region));
      }
      if (points.size() < 2) throw std::invalid_argument("line " + line.name + " has fewer than two active points");
      std::vector<WrapSurface> surfaces;
      std::vector<size_t> surface_region;
      for (const auto& name : line.obstacles) {
        const auto& o = *std::find_if(muscle.obstacles.begin(), muscle.obstacles.end(),
                                      [&](const auto& x) { return x.name == name; });
        surfaces.push_back(WrapSurface::from_obstacle(o, motions[region_.at(o.region)]));
        surface_region.push_back(region_.at(o.region));
      }
      LinePath path{.name = line.name, .points = {points.front()}, .point_regions = {regions.front()}};
      for (size_t s = 0; s + 1 < points.size(); ++s) {
        WrapPath seg{.points = {points[s], points[s + 1]}, .length = (points[s + 1] - points[s]).norm()};
        size_t on = 0;  // the region of the obstacle shaping the segment
        // The first obstacle the segment touches shapes it.
        for (size_t k = 0; k < surfaces.size(); ++k) {
          const auto key = std::make_tuple(m, l, s, k);
          WrapOptions o = options_;
          if (const auto w = winding_.find(key); w != winding_.end()) o.previous_winding = w->second;
          WrapPath wrapped = wrap_segment(points[s], points[s + 1], surfaces[k], o);
          if (wrapped.endpoint_inside) path.endpoint_inside.push_back(line.obstacles[k]);
          if (!wrapped.wrapped) {
            if (remember) winding_.erase(key);
            continue;
          }
          if (remember) winding_[key] = wrapped.winding;
          seg = std::move(wrapped);
          on = surface_region[k];
          path.wrapped = true;
          break;
        }
        path.points.insert(path.points.end(), seg.points.begin() + 1, seg.points.end());
        path.point_regions.insert(path.point_regions.end(), seg.points.size() - 2, on);
        path.point_regions.push_back(regions[s + 1]);
        path.length += seg.length;
      }
      out.lines.push_back(std::move(path));
    }
  } catch (const std::exception& e) {
    out.lines.clear();
    out.error = "muscle " + muscle.name + ": " + e.what();
  }
  return out;
}

}  // namespace msk::wrapping
