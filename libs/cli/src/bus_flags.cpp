#include <cli/bus_flags.hpp>

#include <bus/vendor.hpp>

namespace msk::cli {

void BusFlags::add_to(CLI::App& app) {
  app.add_option("--vendor", vendor, "DDS vendor: cyclone or fastdds (default: MSK_DDS_VENDOR, else cyclone)");
  app.add_option("--domain", domain, "DDS domain (default: MSK_DDS_DOMAIN, else 0)");
  app.add_option("--config", config, "vendor configuration file (deploy/)");
  app.add_option("--partition", partition, "DDS partition to join (default: none)");
  app.add_option("--stream-mode", stream_mode,
                 "frame streams: live (a slow reader loses frames, counted) or lossless (a slow reader slows the "
                 "source) (default: MSK_STREAM_MODE, else live)");
  app.add_option("--stream-ownership", stream_ownership,
                 "frame streams: shared, or exclusive (a deployment with hot standbys) "
                 "(default: MSK_STREAM_OWNERSHIP, else shared)");
  app.add_option("--ownership-strength", ownership_strength,
                 "ownership strength of the frame stream writers: readers take the strongest live replica "
                 "(default: MSK_OWNERSHIP_STRENGTH, else 0)")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--stream-lease-ms", stream_lease_ms,
                 "liveliness lease of the frame stream writers: how soon readers move to a standby after a "
                 "crash (default: MSK_STREAM_LEASE_MS, else the participant lease)")
      ->check(CLI::Range(0, 3600000));
  app.add_option("--security", security,
                 "DDS Security: this participant's identity folder, as msk-security writes it (certificate, key, "
                 "permissions, the CAs, governance) (default: MSK_DDS_SECURITY, else unsecured)");
}

bus::ParticipantOptions BusFlags::participant(const std::string& name) const {
  bus::ParticipantOptions po = bus::options_from_environment({.name = name});
  if (!vendor.empty()) po.vendor = bus::parse_vendor(vendor);
  if (domain >= 0) po.domain = static_cast<uint32_t>(domain);
  if (!config.empty()) po.config_file = config;
  if (!partition.empty()) po.partition = partition;
  if (!stream_mode.empty()) po.streams.mode = bus::parse_stream_mode(stream_mode);
  if (!stream_ownership.empty()) po.streams.ownership = bus::parse_ownership(stream_ownership);
  if (ownership_strength >= 0) po.streams.ownership_strength = ownership_strength;
  if (stream_lease_ms >= 0) po.streams.lease = std::chrono::milliseconds(stream_lease_ms);
  if (!security.empty()) po.security = msk::security::files_in(security);
  return po;
}

}  // namespace msk::cli
