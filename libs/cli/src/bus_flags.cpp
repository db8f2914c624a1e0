#include <cli/bus_flags.hpp>

#include <bus/vendor.hpp>

namespace msk::cli {

void BusFlags::add_to(CLI::App& app) {
  app.add_option("--vendor", vendor, "DDS vendor: cyclone or fastdds (default: MSK_DDS_VENDOR, else cyclone)");
  app.add_option("--domain", domain, "DDS domain (default: MSK_DDS_DOMAIN, else 0)");
  app.add_option("--config", config, "vendor configuration file (deploy/)");
  app.add_option("--partition", partition, "DDS partition to join (default: none)");
}

bus::ParticipantOptions BusFlags::participant(const std::string& name) const {
  bus::ParticipantOptions po = bus::options_from_environment({.name = name});
  if (!vendor.empty()) po.vendor = bus::parse_vendor(vendor);
  if (domain >= 0) po.domain = static_cast<uint32_t>(domain);
  if (!config.empty()) po.config_file = config;
  if (!partition.empty()) po.partition = partition;
  return po;
}

}  // namespace msk::cli
