#pragma once
/// \file Integration-test harness: in-process participants on an isolated domain and
/// partition, waits on conditions with timeouts, every test run against every vendor pair.
#include <bus/participant.hpp>
#include <bus/vendor.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace msk::testing {

/// Which vendor writes and which reads in one run of a test.
struct VendorPair {
  bus::Vendor writer;
  bus::Vendor reader;
  /// "cyclone_to_fastdds" etc., for test names.
  std::string name() const;
};

/// gtest printer, so test names read "cyclone_to_fastdds" instead of bytes.
inline void PrintTo(const VendorPair& pair, std::ostream* os) { *os << pair.name(); }

/// Every writer/reader combination of the vendors built in (same-vendor and cross-vendor).
std::vector<VendorPair> all_vendor_pairs();

/// gtest name generator for VendorPair parameters.
std::string vendor_pair_name(const ::testing::TestParamInfo<VendorPair>& info);

/// The domain id of this test process: $MSK_TEST_DOMAIN, else derived from the pid.
uint32_t test_domain();

/// A partition name unique to this process and call.
std::string unique_partition();

/// The loopback config file of `vendor` in deploy/ (compiled-in path).
std::string loopback_config(bus::Vendor vendor);

/// Options for a participant of `vendor` on the test domain, in `partition`, loopback only,
/// its frame streams in `mode`.
bus::ParticipantOptions test_options(bus::Vendor vendor, const std::string& partition,
                                     bus::StreamMode mode = bus::StreamMode::live);

/// A topic name for type T under `prefix` ("::" is not allowed in DDS topic names).
std::string topic_for_type(const std::string& prefix, const std::string& type_name);

/// Polls `condition` until it holds or `timeout` passes; true if it held.
bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout);

/// Default wait for discovery and delivery (cross-vendor discovery can take ~1 s).
inline constexpr std::chrono::milliseconds kWait{15000};

/// Fixture: one writer-side and one reader-side participant for the pair under test,
/// sharing a fresh partition so tests never see each other's samples.
class BusPairTest : public ::testing::TestWithParam<VendorPair> {
 protected:
  void SetUp() override;
  bus::Participant& writer_side() { return *writer_side_; }
  bus::Participant& reader_side() { return *reader_side_; }
  const std::string& partition() const { return partition_; }

 private:
  std::string partition_;
  std::unique_ptr<bus::Participant> writer_side_;
  std::unique_ptr<bus::Participant> reader_side_;
};

}  // namespace msk::testing
