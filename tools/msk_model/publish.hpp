#pragma once
// msk-model publish: puts a model on the bus as keyed transient-local parts.
#include <bus/participant.hpp>
#include <model/patient_model.hpp>

namespace msk::cli {

/// Publishes `model` and keeps the parts available to late joiners for `seconds`
/// (0: until SIGINT/SIGTERM). Returns the process exit status.
int publish(const model::PatientModel& model, const bus::ParticipantOptions& options, double seconds);

}  // namespace msk::cli
