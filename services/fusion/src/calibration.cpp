#include <fusion/calibration.hpp>

#include <cmath>
#include <stdexcept>

namespace msk::fusion {

CalibrationResult calibrate_clusters(const model::PatientModel& model, const MarkerModel& anatomical,
                                     const io::MarkerTrial& trial, const CalibrationOptions& options) {
  const int64_t rows = trial.frame_count();
  const int64_t first = options.first_frame;
  const int64_t last = options.frame_count > 0 ? first + options.frame_count : rows;
  if (first < 0 || first >= rows || last > rows || last <= first)
    throw std::invalid_argument("calibration: frames " + std::to_string(first) + ".." + std::to_string(last) +
                                " are outside the " + std::to_string(rows) + " frames of " + trial.source);
  FrameRegistrar registrar(model, anatomical, trial.marker_names, options.registration);

  struct Accum {
    ClusterCalibration report;
    std::vector<size_t> index;
    std::vector<std::vector<Eigen::Vector3d>> samples;
  };
  std::map<std::string, Accum> acc;
  for (const auto& [region, markers] : options.clusters) {
    if (!model.find_region(region))
      throw std::invalid_argument("calibration: region " + region + " is not in the model");
    Accum& a = acc[region];
    a.report.region = region;
    for (const auto& name : markers) {
      const auto k = trial.marker_index(name);
      if (!k) throw std::invalid_argument("calibration: cluster marker " + name + " is not in " + trial.source);
      a.index.push_back(static_cast<size_t>(*k));
      a.report.markers.push_back(name);
    }
    a.samples.resize(markers.size());
  }

  std::vector<Eigen::Vector3d> positions(trial.marker_names.size());
  std::vector<uint8_t> valid(trial.marker_names.size());
  for (int64_t f = first; f < last; ++f) {
    for (size_t m = 0; m < positions.size(); ++m) {
      valid[m] = trial.is_valid(f, static_cast<Eigen::Index>(m)) ? 1 : 0;
      positions[m] = valid[m] ? trial.position(f, static_cast<Eigen::Index>(m)) : Eigen::Vector3d::Zero();
    }
    const auto& est = registrar.solve(positions, valid);
    for (auto& [region, a] : acc) {
      const RegionEstimate* e = nullptr;
      for (const auto& x : est)
        if (x.region == region) e = &x;
      if (e->quality == PoseQuality::unsolved) continue;
      ++a.report.frames_used;
      a.report.anatomical_rms += e->residual_rms;
      a.report.used_joint_centre = a.report.used_joint_centre || e->used_joint_centre;
      const model::Pose inv = e->motion.inverse();
      for (size_t i = 0; i < a.index.size(); ++i)
        if (valid[a.index[i]]) a.samples[i].push_back(inv * positions[a.index[i]]);
    }
  }

  CalibrationResult out{.markers = anatomical};
  for (auto& [region, a] : acc) {
    if (a.report.frames_used == 0)
      throw std::invalid_argument("calibration: region " + region +
                                  " could not be placed from its anatomical markers in " + trial.source + " frames " +
                                  std::to_string(first) + ".." + std::to_string(last));
    a.report.anatomical_rms /= a.report.frames_used;
    TrackedRegion* tr = out.markers.find(region);
    for (size_t i = 0; i < a.index.size(); ++i) {
      const auto& s = a.samples[i];
      if (s.empty())
        throw std::invalid_argument("calibration: cluster marker " + a.report.markers[i] + " is never valid");
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : s) mean += p;
      mean /= static_cast<double>(s.size());
      double sq = 0;
      for (const auto& p : s) sq += (p - mean).squaredNorm();
      a.report.spread_m.push_back(std::sqrt(sq / static_cast<double>(s.size())));
      // A marker that was anatomical already is replaced by its calibrated position.
      std::erase_if(tr->markers, [&](const TrackedMarker& t) { return t.marker == a.report.markers[i]; });
      tr->markers.push_back({a.report.markers[i], mean, options.cluster_weight});
    }
    out.regions.push_back(std::move(a.report));
  }
  return out;
}

}  // namespace msk::fusion
