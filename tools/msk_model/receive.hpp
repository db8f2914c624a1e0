#pragma once
// msk-model receive: waits for a complete model on the bus and prints it.
#include <bus/participant.hpp>

#include <string>

namespace msk::cli {

/// Waits up to `timeout_s` for a complete model of `subject` (empty: any) whose revision is
/// at least `min_revision`, prints its parts, and returns 0; on timeout prints the parts
/// still missing and returns 1.
int receive(const bus::ParticipantOptions& options, const std::string& subject, uint32_t min_revision,
            double timeout_s);

}  // namespace msk::cli
