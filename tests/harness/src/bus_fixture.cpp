#include <harness/bus_fixture.hpp>

#include <atomic>
#include <cstdlib>
#include <thread>

#include <unistd.h>

#ifndef MSK_DEPLOY_DIR
#error "MSK_DEPLOY_DIR must be defined by the build"
#endif

namespace msk::testing {

std::string VendorPair::name() const {
  return std::string(bus::to_string(writer)) + "_to_" + std::string(bus::to_string(reader));
}

std::vector<VendorPair> all_vendor_pairs() {
  std::vector<VendorPair> pairs;
  for (bus::Vendor w : bus::available_vendors())
    for (bus::Vendor r : bus::available_vendors()) pairs.push_back({w, r});
  return pairs;
}

std::string vendor_pair_name(const ::testing::TestParamInfo<VendorPair>& info) { return info.param.name(); }

uint32_t test_domain() {
  if (const char* d = std::getenv("MSK_TEST_DOMAIN")) return static_cast<uint32_t>(std::atoi(d)) % 200;
  return 100 + static_cast<uint32_t>(getpid()) % 100;
}

std::string unique_partition() {
  static std::atomic<int> counter{0};
  return "msk-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
}

std::string loopback_config(bus::Vendor vendor) {
  return std::string(MSK_DEPLOY_DIR) +
         (vendor == bus::Vendor::cyclone ? "/cyclonedds/loopback.xml" : "/fastdds/loopback.xml");
}

bus::ParticipantOptions test_options(bus::Vendor vendor, const std::string& partition, bus::StreamMode mode) {
  bus::ParticipantOptions o{.vendor = vendor,
                            .domain = test_domain(),
                            .name = "msk-test",
                            .config_file = loopback_config(vendor),
                            .partition = partition};
  o.streams.mode = mode;
  return o;
}

std::string topic_for_type(const std::string& prefix, const std::string& type_name) {
  std::string out = prefix;
  for (char c : type_name) out += c == ':' ? '_' : c;
  return out;
}

bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!condition()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

void BusPairTest::SetUp() {
  partition_ = unique_partition();
  writer_side_ = std::make_unique<bus::Participant>(test_options(GetParam().writer, partition_));
  reader_side_ = std::make_unique<bus::Participant>(test_options(GetParam().reader, partition_));
}

}  // namespace msk::testing
