// The bus options of every command line: which vendor, domain, configuration file and
// partition a program's participant joins. Options not given fall back to the environment
// (MSK_DDS_VENDOR, MSK_DDS_DOMAIN, MSK_DDS_CONFIG_DIR), then to bus::ParticipantOptions.
#pragma once

#include <bus/participant.hpp>

#include <CLI/CLI.hpp>

#include <string>

namespace msk::cli {

/// The values of --vendor, --domain, --config, --partition, --stream-mode, --ownership-strength
/// --stream-lease-ms and --security as given (empty / -1: not given).
struct BusFlags {
  std::string vendor;            ///< "cyclone" or "fastdds"
  int domain = -1;               ///< DDS domain id
  std::string config;            ///< vendor configuration file (deploy/)
  std::string partition;         ///< DDS partition every endpoint joins
  std::string stream_mode;       ///< "live" or "lossless"
  std::string stream_ownership;  ///< "shared" or "exclusive"
  int ownership_strength = -1;   ///< of the frame stream writers
  int stream_lease_ms = -1;      ///< liveliness lease of the frame stream writers
  std::string security;          ///< DDS Security identity folder (msk-security)

  /// Adds the options to `app` (or a subcommand), bound to this object, which must
  /// outlive the parsing.
  void add_to(CLI::App& app);

  /// The participant options for a program called `name`: the environment's, overridden by
  /// whatever was given on the command line.
  /// \throws bus::ConfigError for an unknown vendor (here or in the environment) or a bad
  /// domain in the environment.
  bus::ParticipantOptions participant(const std::string& name) const;
};

}  // namespace msk::cli
