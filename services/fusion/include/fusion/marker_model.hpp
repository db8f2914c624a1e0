#pragma once
/// \file Which observed markers track which region, and where each sits on its region in
/// the rest pose. Built from the patient model's motion landmarks (matched by name, or
/// through a marker → landmark mapping) and extended by calibration with technical clusters
/// that the model does not carry.
#include <model/patient_model.hpp>

#include <Eigen/Core>

#include <map>
#include <span>
#include <string>
#include <vector>

namespace msk::fusion {

/// A marker tracked on a region.
struct TrackedMarker {
  std::string marker;             ///< name in the marker stream
  Eigen::Vector3d rest_position;  ///< where it sits on the region, rest-pose model frame (m)
  double weight = 1.0;            ///< relative reliability in the weighted fit (> 0)
};

/// The markers of one region.
struct TrackedRegion {
  std::string region;
  std::vector<TrackedMarker> markers;
};

/// Markers per region, in the model's region order (regions without markers included).
struct MarkerModel {
  std::vector<TrackedRegion> regions;
  /// The region entry named `name`, or nullptr.
  const TrackedRegion* find(const std::string& name) const;
  TrackedRegion* find(const std::string& name);
  /// Total number of tracked markers.
  size_t marker_count() const;
};

/// A marker standing for a model landmark under another name (e.g. RASI for R_ASIS).
struct MarkerAssignment {
  std::string marker;
  std::string landmark;
  double weight = 1.0;
  /// A skin marker sits this far outside its bony landmark (marker radius + soft tissue, m):
  /// the tracked position is moved out along the normal of the region's nearest bone surface.
  double skin_offset_m = 0.0;
};

/// How landmarks become tracked markers.
struct MarkerModelOptions {
  /// Markers named differently from their landmarks; other markers match landmarks by name.
  std::vector<MarkerAssignment> assignments;
  /// Also track anatomical landmarks (motion_landmark false) that a marker is named after.
  bool include_anatomical = false;
  /// Per-marker weight overrides (marker name → weight > 0).
  std::map<std::string, double> weights;
};

/// The markers of `marker_names` (the stream's names) that stand for landmarks of `model`,
/// per region. Markers matching no landmark are left out (calibration may add them).
/// \throws std::invalid_argument when an assignment or weight names a landmark or marker
///   that does not exist, a weight is not positive and finite, a skin offset is negative or
///   not finite or its region has no bone surface, or one marker would track two regions.
MarkerModel make_marker_model(const model::PatientModel& model, std::span<const std::string> marker_names,
                              const MarkerModelOptions& options = {});

}  // namespace msk::fusion
