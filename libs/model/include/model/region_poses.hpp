#pragma once
/// \file A motion/regions sample (wire::RegionPoses, as the fusion service publishes it) read as
/// the motion of every region of a model, for the services that follow the region poses.
#include <model/patient_model.hpp>

#include <wire/types.hpp>

#include <string>
#include <vector>

namespace msk::model {

/// The region motions of one motion/regions sample.
struct SampleMotions {
  /// One motion per model region, in `PatientModel::regions` order: rest pose → current pose,
  /// model frame (m). A region the sample has no pose for gets a NaN translation, so any use
  /// of it shows up as not finite.
  std::vector<Pose> motions;
  /// The model regions the sample has no pose for, in model order.
  std::vector<std::string> missing;
};

/// The motion of every region of `model` in `sample`: each pose's quaternion (w, x, y, z) is
/// normalised; a zero or non-finite quaternion makes that motion's translation NaN (unusable,
/// like a missing pose, though the region is not listed as missing). A region named twice
/// takes its last pose; poses of regions the model does not have are ignored. The sample's
/// subject and revision are not checked here. Never throws for hostile values.
SampleMotions sample_motions(const PatientModel& model, const msk::wire::RegionPoses& sample);

/// `names` joined by ", " (for messages naming regions).
std::string join_names(const std::vector<std::string>& names);

}  // namespace msk::model
