#pragma once
// Conversions between the patient model and the protobuf messages of proto/msk/atlas.proto.
#include <model/patient_model.hpp>

#include "msk/atlas.pb.h"

#include <string>

namespace msk::atlas::detail {

Eigen::Vector3d from_proto(const msk::atlas::Vec3& v);
void to_proto(const Eigen::Vector3d& v, msk::atlas::Vec3* out);
model::Pose from_proto(const msk::atlas::Pose& p);
void to_proto(const model::Pose& p, msk::atlas::Pose* out);
model::Landmark from_proto(const msk::atlas::Landmark& l);
void to_proto(const model::Landmark& l, msk::atlas::Landmark* out);
model::LineOfAction from_proto(const msk::atlas::LineOfAction& l);
void to_proto(const model::LineOfAction& l, msk::atlas::LineOfAction* out);
model::Obstacle from_proto(const msk::atlas::Obstacle& o);
void to_proto(const model::Obstacle& o, msk::atlas::Obstacle* out);
model::Joint from_proto(const msk::atlas::Joint& j);
void to_proto(const model::Joint& j, msk::atlas::Joint* out);
/// A muscle whose areas and lines are inline (a resolved muscle).
model::Muscle from_proto(const msk::atlas::Muscle& m);
void to_proto(const model::Muscle& m, msk::atlas::Muscle* out);

}  // namespace msk::atlas::detail
