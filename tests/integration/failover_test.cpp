// Hot standby across processes, on every vendor pair: two msk-fusion processes of one failover
// group (the primary on the pair's writer vendor with ownership strength 2, the standby on its
// reader vendor with 1, exclusive ownership, a 300 ms lease) fuse the phantom's walk streamed
// live at 100 Hz. The primary is killed with SIGKILL mid-stream; a consumer (in this process)
// still gets the region poses of every frame index, and the standby says it took over.
#include <harness/bus_fixture.hpp>
#include <harness/status_board.hpp>

#include <bus/reader.hpp>
#include <bus/topics.hpp>
#include <fusion/source/inputs.hpp>
#include <fusion/source/motion_source.hpp>
#include <model/model_bus.hpp>
#include <model/phantom.hpp>
#include <process/child_process.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#include <csignal>
#include <map>
#include <set>
#include <thread>

#ifndef MSK_FUSION
#error "MSK_FUSION must name the msk-fusion executable"
#endif

namespace {

using namespace msk::testing;
using namespace msk;
using process::ChildProcess;
using process::ChildSpec;
using process::ChildStdout;

using Failover = ::testing::TestWithParam<VendorPair>;

constexpr int kFrames = 600;  // 6 s at 100 Hz
constexpr int kLeaseMs = 300;

bus::ParticipantOptions exclusive_options(bus::Vendor vendor, const std::string& partition) {
  auto o = test_options(vendor, partition);
  o.streams.ownership = bus::Ownership::exclusive;
  return o;
}

ChildProcess start_replica(bus::Vendor vendor, const std::string& partition, const std::string& name, int strength) {
  return ChildProcess(
      ChildSpec{.program = MSK_FUSION,
                .args = {"--vendor", std::string(bus::to_string(vendor)), "--domain", std::to_string(test_domain()),
                         "--partition", partition, "--config", loopback_config(vendor), "--model-subject", "phantom",
                         "--failover-group", "fusion", "--stream-ownership", "exclusive", "--ownership-strength",
                         std::to_string(strength), "--stream-lease-ms", std::to_string(kLeaseMs), "--quiet"},
                .env = {"MSK_SERVICE_NAME=" + name},
                .out = ChildStdout::to_stderr});
}

TEST_P(Failover, KillingThePrimaryLosesNoFrame) {
  const auto partition = unique_partition();
  bus::Participant side(exclusive_options(GetParam().writer, partition));
  bus::Participant consumer_side(exclusive_options(GetParam().writer, partition));
  model::ModelPublisher models(side);
  models.publish(model::make_phantom_model());
  auto input = fusion::source::load_input({.phantom = true, .phantom_frames = kFrames});
  fusion::source::MotionSource source(side, std::move(input.trial), {.subject = input.subject});
  bus::Reader<wire::RegionPoses> poses(consumer_side, bus::topics::regions,
                                       bus::keep_all(bus::qos_for(bus::QosProfile::stream)));
  StatusBoard board(consumer_side);

  auto primary = std::make_optional(start_replica(GetParam().writer, partition, "fusion-a", 2));
  auto standby = start_replica(GetParam().reader, partition, "fusion-b", 1);
  ASSERT_TRUE(
      wait_until([&] { return board.role_is("fusion-a", "primary") && board.role_is("fusion-b", "standby"); }, kWait))
      << "fusion-a " << (board.get("fusion-a") ? board.get("fusion-a")->role : "?") << ", fusion-b "
      << (board.get("fusion-b") ? board.get("fusion-b")->role : "?");
  ASSERT_TRUE(source.wait_for_subscribers(2, kWait));
  ASSERT_TRUE(poses.wait_for_matched(2, kWait));

  std::thread streaming([&] { source.stream({}); });
  std::set<uint64_t> got;
  size_t samples = 0;
  auto drain = [&] {
    while (auto s = poses.try_take()) got.insert(s->data.header.frame_index), ++samples;
  };
  const bool midway = wait_until([&] { return drain(), got.size() >= kFrames / 3; }, kWait);
  ::kill(primary->pid(), SIGKILL);
  primary.reset();
  const bool all = wait_until([&] { return drain(), got.size() >= kFrames; }, kWait);
  streaming.join();
  ASSERT_TRUE(midway) << got.size() << " frames before the kill";
  EXPECT_TRUE(all) << got.size() << " of " << kFrames << " frames";
  std::vector<uint64_t> missing;
  for (uint64_t f = 0; f < kFrames; ++f)
    if (!got.count(f)) missing.push_back(f);
  EXPECT_TRUE(missing.empty()) << missing.size() << " frames missing, first " << missing.front();
  EXPECT_TRUE(wait_until([&] { return board.role_is("fusion-b", "primary"); }, kWait));
  const auto* s = board.get("fusion-b");
  ASSERT_NE(s, nullptr);
  EXPECT_NE(s->message.find("primary"), std::string::npos) << s->message;
  // The resend repeats what the dead primary may not have delivered: a few frames twice.
  std::printf("failover: %zu samples for %d frames (%zu repeated)\n", samples, kFrames, samples - got.size());
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, Failover, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
