#pragma once
/// \file Neighbouring muscles: the pairs whose surfaces touch or come close, between which
/// muscle–muscle impenetrability is enforced (each muscle treats its neighbours' current
/// surfaces as obstacles, BoneObstacle with the identity motion).
#include <model/patient_model.hpp>

#include <utility>
#include <vector>

namespace msk::wrapping {

/// The pairs (i, j), i < j, of `model.muscles` whose rest surfaces come within `distance_m`
/// of each other or overlap (a vertex of one inside the other).
/// \throws std::invalid_argument when a muscle's mesh part is missing or fails check(), or
///   distance_m is negative or not finite.
std::vector<std::pair<size_t, size_t>> neighbouring_muscles(const model::PatientModel& model,
                                                            double distance_m = 0.003);

}  // namespace msk::wrapping
