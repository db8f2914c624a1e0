#pragma once
/// \file The patient model as keyed wire parts (idl/model.idl) and back.
#include <model/errors.hpp>
#include <model/patient_model.hpp>

#include <wire/types.hpp>

namespace msk::model {

/// The ModelInfo announcing the parts of `model` at its revision.
msk::wire::ModelInfo to_wire_info(const PatientModel& model);
msk::wire::MeshPart to_wire(const MeshPart& part, const PatientModel& model);
msk::wire::BodyRegion to_wire(const Region& region, const PatientModel& model);
msk::wire::JointDefinition to_wire(const Joint& joint, const PatientModel& model);
msk::wire::MuscleDefinition to_wire(const Muscle& muscle, const PatientModel& model);

/// Converts wire parts back; \throws ModelError naming the part and what is wrong.
MeshPart from_wire(const msk::wire::MeshPart& part);
Region from_wire(const msk::wire::BodyRegion& region);
Joint from_wire(const msk::wire::JointDefinition& joint);
Muscle from_wire(const msk::wire::MuscleDefinition& muscle);

}  // namespace msk::model
