// Hot standby across processes, on every vendor pair: two msk-fusion processes of one failover
// group (the primary on the pair's writer vendor with ownership strength 2, the standby on its
// reader vendor with 1, exclusive ownership, a 300 ms lease) fuse the phantom's walk streamed
// live at 100 Hz. The primary is killed with SIGKILL mid-stream; a consumer (in this process)
// still gets the region poses of every frame index, and the standby says it took over. The
// same for a wrapping shard (shard 1 of 2 of the phantom's muscles, after a msk-fusion
// process): every frame index of its muscles' lines of action.
#include <harness/bus_fixture.hpp>
#include <harness/status_board.hpp>

#include <bus/reader.hpp>
#include <bus/topics.hpp>
#include <fusion/source/inputs.hpp>
#include <fusion/source/motion_source.hpp>
#include <model_bus/model_bus.hpp>
#include <model/phantom.hpp>
#include <process/child_process.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#include <csignal>
#include <functional>
#include <map>
#include <set>
#include <thread>

#if !defined(MSK_FUSION) || !defined(MSK_WRAPPING)
#error "MSK_FUSION and MSK_WRAPPING must name the msk-fusion and msk-wrapping executables"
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

/// A stage's process on `vendor` with exclusive frame streams: a replica of failover `group`
/// with ownership `strength`, or (empty group) not replicated.
ChildProcess start_stage(const char* program, bus::Vendor vendor, const std::string& partition, const std::string& name,
                         const std::string& group, int strength, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"--vendor",
                                std::string(bus::to_string(vendor)),
                                "--domain",
                                std::to_string(test_domain()),
                                "--partition",
                                partition,
                                "--config",
                                loopback_config(vendor),
                                "--model-subject",
                                "phantom",
                                "--stream-ownership",
                                "exclusive",
                                "--stream-lease-ms",
                                std::to_string(kLeaseMs),
                                "--quiet"};
  if (!group.empty())
    args.insert(args.end(), {"--failover-group", group, "--ownership-strength", std::to_string(strength)});
  args.insert(args.end(), extra.begin(), extra.end());
  return ChildProcess(ChildSpec{
      .program = program, .args = std::move(args), .env = {"MSK_SERVICE_NAME=" + name}, .out = ChildStdout::to_stderr});
}

ChildProcess start_replica(bus::Vendor vendor, const std::string& partition, const std::string& name, int strength) {
  return start_stage(MSK_FUSION, vendor, partition, name, "fusion", strength);
}

/// Every frame index below kFrames that `got` lacks.
std::vector<uint64_t> missing_frames(const std::set<uint64_t>& got) {
  std::vector<uint64_t> missing;
  for (uint64_t f = 0; f < kFrames; ++f)
    if (!got.contains(f)) missing.push_back(f);
  return missing;
}

/// What both tests run in this process: the phantom model on the bus, its walk as the motion
/// source, a consumer participant with a status board.
struct PhantomSide {
  PhantomSide(const VendorPair& pair, const std::string& partition)
      : side(exclusive_options(pair.writer, partition)),
        consumer(exclusive_options(pair.writer, partition)),
        models(side),
        source(side, phantom_walk(), {.subject = "phantom"}),
        board(consumer) {
    models.publish(model::make_phantom_model());
  }
  static io::MarkerTrial phantom_walk() {
    return fusion::source::load_input({.phantom = true, .phantom_frames = kFrames}).trial;
  }
  bus::Participant side, consumer;
  model::ModelPublisher models;
  fusion::source::MotionSource source;
  StatusBoard board;
};

/// Streams every frame; once `progress()` (which takes what has arrived and says how far the
/// consumer got) reaches a third of them, kills `primary` with SIGKILL, then waits until it
/// reaches all of them. Returns whether it got to the kill and to the end.
std::pair<bool, bool> stream_killing(fusion::source::MotionSource& source, std::optional<ChildProcess>& primary,
                                     const std::function<size_t()>& progress) {
  std::thread streaming([&] { source.stream({}); });
  const bool midway = wait_until([&] { return progress() >= kFrames / 3; }, kWait);
  ::kill(primary->pid(), SIGKILL);
  primary.reset();
  const bool all = wait_until([&] { return progress() >= kFrames; }, kWait);
  streaming.join();
  return {midway, all};
}

TEST_P(Failover, KillingThePrimaryLosesNoFrame) {
  const auto partition = unique_partition();
  PhantomSide p(GetParam(), partition);
  bus::Reader<wire::RegionPoses> poses(p.consumer, bus::topics::regions,
                                       bus::keep_all(bus::qos_for(bus::QosProfile::stream)));
  auto primary = std::make_optional(start_replica(GetParam().writer, partition, "fusion-a", 2));
  auto standby = start_replica(GetParam().reader, partition, "fusion-b", 1);
  ASSERT_TRUE(wait_until(
      [&] { return p.board.role_is("fusion-a", "primary") && p.board.role_is("fusion-b", "standby"); }, kWait))
      << "fusion-a " << (p.board.get("fusion-a") ? p.board.get("fusion-a")->role : "?") << ", fusion-b "
      << (p.board.get("fusion-b") ? p.board.get("fusion-b")->role : "?");
  ASSERT_TRUE(p.source.wait_for_subscribers(2, kWait));
  ASSERT_TRUE(poses.wait_for_matched(2, kWait));

  std::set<uint64_t> got;
  size_t samples = 0;
  const auto [midway, all] = stream_killing(p.source, primary, [&] {
    while (auto s = poses.try_take()) got.insert(s->data.header.frame_index), ++samples;
    return got.size();
  });
  ASSERT_TRUE(midway) << got.size() << " frames before the kill";
  EXPECT_TRUE(all) << got.size() << " of " << kFrames << " frames";
  const auto missing = missing_frames(got);
  EXPECT_TRUE(missing.empty()) << missing.size() << " frames missing, first " << missing.front();
  EXPECT_TRUE(wait_until([&] { return p.board.role_is("fusion-b", "primary"); }, kWait));
  const auto* s = p.board.get("fusion-b");
  ASSERT_NE(s, nullptr);
  EXPECT_NE(s->message.find("primary"), std::string::npos) << s->message;
  // The resend repeats what the dead primary may not have delivered: a few frames twice.
  std::printf("failover: %zu samples for %d frames (%zu repeated)\n", samples, kFrames, samples - got.size());
}

TEST_P(Failover, KillingAWrappingShardsPrimaryLosesNoFrameOfItsMuscles) {
  const auto partition = unique_partition();
  PhantomSide p(GetParam(), partition);
  bus::Reader<wire::LineOfActionPaths> lines(p.consumer, bus::topics::lines,
                                             bus::keep_all(bus::qos_for(bus::QosProfile::stream)));
  // Shard 1 of 2 of the phantom's muscles, sorted by name and dealt round-robin.
  const std::vector<std::string> shard{"adductor_r", "iliopsoas_r"};
  const std::vector<std::string> shard_args{"--shard", "1/2", "--no-deform"};
  // Fusion holds its frames until both replicas read its poses.
  auto fusion = start_stage(MSK_FUSION, GetParam().writer, partition, "fusion", "", 0, {"--wait-subscribers", "2"});
  auto primary = std::make_optional(
      start_stage(MSK_WRAPPING, GetParam().writer, partition, "wrapping-1", "wrapping-1", 2, shard_args));
  auto standby =
      start_stage(MSK_WRAPPING, GetParam().reader, partition, "wrapping-1-standby", "wrapping-1", 1, shard_args);
  ASSERT_TRUE(wait_until(
      [&] { return p.board.role_is("wrapping-1", "primary") && p.board.role_is("wrapping-1-standby", "standby"); },
      kWait));
  ASSERT_TRUE(p.source.wait_for_subscribers(1, kWait));
  ASSERT_TRUE(lines.wait_for_matched(2, kWait));

  std::map<std::string, std::set<uint64_t>> got;
  auto fewest = [&] {
    size_t n = kFrames;
    for (const auto& m : shard) n = std::min(n, got[m].size());
    return n;
  };
  const auto [midway, all] = stream_killing(p.source, primary, [&] {
    while (auto s = lines.try_take()) got[s->data.muscle].insert(s->data.header.frame_index);
    return fewest();
  });
  ASSERT_TRUE(midway) << fewest() << " frames before the kill";
  EXPECT_TRUE(all) << fewest() << " of " << kFrames << " frames";
  for (const auto& m : shard) {
    const auto missing = missing_frames(got[m]);
    EXPECT_TRUE(missing.empty()) << m << ": " << missing.size() << " frames missing, first " << missing.front();
  }
  EXPECT_EQ(got.size(), shard.size()) << "lines of a muscle outside the shard";
  EXPECT_TRUE(wait_until([&] { return p.board.role_is("wrapping-1-standby", "primary"); }, kWait));
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, Failover, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
