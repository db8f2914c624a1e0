#pragma once
// Carries every part of the atlas through a deformation into the scaled model.
#include "deformation.hpp"

namespace msk::scaling::detail {

/// The scaled model: meshes from `d.meshes`, every other point through `d.point`,
/// obstacle frames and sizes and joint axes through `d.jacobian`. Revision atlas + 1.
model::PatientModel apply_deformation(const model::PatientModel& atlas, const Deformation& d);

}  // namespace msk::scaling::detail
