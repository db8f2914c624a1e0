#pragma once
// Factories of the vendor backends; each is compiled only when its vendor is built.
#include <bus/participant.hpp>

#include <memory>

namespace bus::detail {
std::shared_ptr<ParticipantBackend> make_cyclone_participant(const ParticipantOptions& options);
std::shared_ptr<ParticipantBackend> make_fastdds_participant(const ParticipantOptions& options);
/// Throws ConfigError naming `path` when it is not a readable file.
void require_readable_file(const std::string& path, const char* what);
}  // namespace bus::detail
