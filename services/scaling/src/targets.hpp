#pragma once
// Patient landmarks matched to atlas landmarks and brought into the atlas's frame and rest
// posture: per region a rigid alignment (children rotate about their joint centre when a
// landmark sits there), so scaling sees size and shape, not where the patient stood.
#include <model/patient_model.hpp>
#include <scaling/patient_landmarks.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace msk::scaling::detail {

/// One atlas point with the position the patient asks for, in the atlas frame.
struct Target {
  std::string name;    ///< atlas landmark name (or "<joint>@<region>" for a joint centre seen from the parent)
  std::string region;  ///< region the point belongs to
  Eigen::Vector3d atlas = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  LandmarkKind kind = LandmarkKind::bony;
  double skin_offset_m = 0;
  double weight = 1;
};

struct Targets {
  std::vector<Target> points;
  std::vector<std::string> warnings;
};

/// Regions in parent-before-child order. \throws model::ModelError for an unknown parent or a cycle.
std::vector<const model::Region*> regions_parent_first(const model::PatientModel& model);

/// Matches and aligns. \throws std::invalid_argument as scale_model documents.
Targets align_targets(const model::PatientModel& atlas, const PatientLandmarks& patient);

}  // namespace msk::scaling::detail
