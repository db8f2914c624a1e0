#include "verbs.hpp"

#include <bus/vendor.hpp>

namespace msk::recorder::cli {

std::atomic<bool> g_stop{false};

void BusFlags::add_to(CLI::App& app) {
  app.add_option("--vendor", vendor, "DDS vendor: cyclone or fastdds (default: MSK_DDS_VENDOR, else cyclone)");
  app.add_option("--domain", domain, "DDS domain (default: MSK_DDS_DOMAIN, else 0)");
  app.add_option("--config", config, "vendor configuration file");
  app.add_option("--partition", partition, "DDS partition to join");
}

bus::ParticipantOptions BusFlags::participant(const std::string& name) const {
  bus::ParticipantOptions po = bus::options_from_environment({.name = name});
  if (!vendor.empty()) po.vendor = bus::parse_vendor(vendor);
  if (domain >= 0) po.domain = static_cast<uint32_t>(domain);
  if (!config.empty()) po.config_file = config;
  if (!partition.empty()) po.partition = partition;
  return po;
}

void TopicFlags::add_to(CLI::App& app) {
  app.add_option("--topic", selection.topics, "a topic to take (repeatable; default: every topic)");
  app.add_option("--regex", selection.regexes, "topics matching this regular expression (repeatable)");
  app.add_option("--exclude", selection.exclude_topics, "a topic to leave out (repeatable)");
  app.add_option("--exclude-regex", selection.exclude_regexes, "leave out topics matching this (repeatable)");
}

}  // namespace msk::recorder::cli
