#include "fusion_wire.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace msk::fusion {
namespace {

wire::Pose pose_to_wire(const model::Pose& p) {
  const Eigen::Quaterniond q = p.rotation.normalized();
  return {.q = {q.w(), q.x(), q.y(), q.z()}, .t = {p.translation.x(), p.translation.y(), p.translation.z()}};
}

wire::PoseQuality quality_to_wire(PoseQuality q) {
  switch (q) {
    case PoseQuality::good:
      return wire::PoseQuality::POSE_GOOD;
    case PoseQuality::degraded:
      return wire::PoseQuality::POSE_DEGRADED;
    case PoseQuality::unsolved:
      break;
  }
  return wire::PoseQuality::POSE_UNSOLVED;
}

wire::FrameHeader header(const FusionFrame& f, const model::PatientModel& m, int64_t stamp) {
  return {.frame_index = f.frame_index, .source_stamp_ns = stamp, .model_revision = m.revision};
}

}  // namespace

wire::RegionPoses to_wire_poses(const FusionFrame& frame, const model::PatientModel& model, int64_t stamp) {
  wire::RegionPoses out{.subject = model.subject, .header = header(frame, model, stamp)};
  out.poses.reserve(frame.regions.size());
  for (const auto& r : frame.regions)
    out.poses.push_back({.region = r.region,
                         .transform = pose_to_wire(r.motion),
                         .residual_rms = r.residual_rms,
                         .markers_used = r.markers_used,
                         .quality = quality_to_wire(r.quality)});
  return out;
}

wire::JointCentres to_wire_joints(const FusionFrame& frame, const model::PatientModel& model, int64_t stamp,
                                  const kinematics::InverseKinematics* solver) {
  wire::JointCentres out{.subject = model.subject, .header = header(frame, model, stamp)};
  out.joints.reserve(frame.joints.size());
  for (const auto& j : frame.joints)
    out.joints.push_back({.joint = j.joint,
                          .centre = {j.centre.x(), j.centre.y(), j.centre.z()},
                          .confidence = j.confidence,
                          .coordinates = j.coordinates});
  if (!frame.inverse_kinematics || !solver) return out;
  const kinematics::InverseKinematicsFrame& ik = *frame.inverse_kinematics;
  const kinematics::Multibody& body = solver->multibody();
  out.coordinate_names.reserve(body.coordinates().size());
  for (const auto& c : body.coordinates()) out.coordinate_names.push_back(c.name);
  out.coordinate_values.assign(ik.q.data(), ik.q.data() + ik.q.size());
  out.marker_errors = {.markers_used = static_cast<uint32_t>(ik.markers_used),
                       .total_squared_error = ik.total_squared_error,
                       .rms = ik.rms,
                       .max = ik.max};
  if (ik.max_marker >= 0)
    out.marker_errors.max_marker =
        body.markers()[static_cast<size_t>(solver->marker_tasks()[static_cast<size_t>(ik.max_marker)].marker)].name;
  return out;
}

void from_wire(const wire::MarkerFrame& frame, size_t markers, std::vector<Eigen::Vector3d>& positions,
               std::vector<uint8_t>& valid, size_t& non_finite) {
  if (frame.positions.size() != 3 * markers || frame.valid.size() != markers)
    throw std::invalid_argument("motion/markers sample " + std::to_string(frame.header.frame_index) + " of '" +
                                frame.subject + "' has " + std::to_string(frame.positions.size()) +
                                " coordinates and " + std::to_string(frame.valid.size()) +
                                " flags; the marker set has " + std::to_string(markers) + " markers");
  positions.resize(markers);
  valid.resize(markers);
  non_finite = 0;
  for (size_t m = 0; m < markers; ++m) {
    positions[m] = {frame.positions[3 * m], frame.positions[3 * m + 1], frame.positions[3 * m + 2]};
    valid[m] = frame.valid[m] ? 1 : 0;
    if (valid[m] && !positions[m].allFinite()) valid[m] = 0, ++non_finite;
  }
}

}  // namespace msk::fusion
