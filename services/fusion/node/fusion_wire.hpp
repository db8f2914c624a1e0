#pragma once
// Fusion results on the wire, and marker frames off it.
#include <fusion/engine.hpp>
#include <kinematics/inverse.hpp>
#include <wire/types.hpp>

#include <Eigen/Core>

#include <vector>

namespace msk::fusion {

/// Region poses of a fused frame for topic motion/regions.
wire::RegionPoses to_wire_poses(const FusionFrame& frame, const model::PatientModel& model, int64_t source_stamp_ns);

/// Joint centres of a fused frame for topic motion/joints; with `solver` (the engine's inverse
/// kinematics) and a frame it solved, also every coordinate of its model and the marker errors.
wire::JointCentres to_wire_joints(const FusionFrame& frame, const model::PatientModel& model, int64_t source_stamp_ns,
                                  const kinematics::InverseKinematics* solver = nullptr);

/// Unpacks a marker frame: positions (m) and validity per marker of the stream. A valid
/// marker with a non-finite coordinate is turned into a gap and counted in `non_finite`.
/// \throws std::invalid_argument naming the sample when the arrays do not match `markers`.
void from_wire(const wire::MarkerFrame& frame, size_t markers, std::vector<Eigen::Vector3d>& positions,
               std::vector<uint8_t>& valid, size_t& non_finite);

}  // namespace msk::fusion
