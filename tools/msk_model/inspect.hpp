#pragma once
// msk-model inspect / validate: print a model's parts, landmarks, muscles and mesh reports.
#include <model/patient_model.hpp>

#include <iosfwd>

namespace msk::cli {

/// Prints the model and a validation report per mesh (after repair when `repair` is set);
/// returns the number of meshes that are not closed 2-manifolds.
int inspect(const model::PatientModel& model, bool repair, bool self_intersections, std::ostream& out);

}  // namespace msk::cli
