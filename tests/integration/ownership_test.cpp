// Exclusive ownership of the frame streams on every vendor pair: a reader takes each instance
// from its strongest writer only, and from the next writer once that one has gone (a service
// restarted, a standby taking over).
#include <harness/bus_fixture.hpp>

#include <bus/reader.hpp>
#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <set>

namespace {

using namespace msk::testing;
using msk::wire::RegionPoses;

using Ownership = BusPairTest;

RegionPoses frame(uint64_t index, int64_t stamp) {
  return {.subject = "s", .header = {.frame_index = index, .source_stamp_ns = stamp, .model_revision = 1}};
}

/// The frame stream QoS under exclusive ownership (a deployment with hot standbys).
bus::QosSettings exclusive_stream(int32_t depth = 64) {
  auto q = bus::qos_for(bus::QosProfile::stream, depth);
  q.frame_stream = false;  // as given here, not as the participant's settings say
  q.ownership = bus::Ownership::exclusive;
  return q;
}

bus::QosSettings stream_with_strength(int32_t strength) {
  auto q = exclusive_stream();
  q.ownership_strength = strength;
  return q;
}

/// Frames whose source stamp says which writer sent them.
std::multiset<int64_t> take_stamps(bus::Reader<RegionPoses>& reader, size_t n) {
  std::multiset<int64_t> got;
  wait_until(
      [&] {
        while (auto s = reader.try_take()) got.insert(s->data.header.source_stamp_ns);
        return got.size() >= n;
      },
      kWait);
  return got;
}

TEST_P(Ownership, TheStrongestWriterIsTaken) {
  const std::string topic = "own/strongest";
  bus::Reader<RegionPoses> reader(reader_side(), topic, bus::keep_all(exclusive_stream()));
  bus::Writer<RegionPoses> weak(writer_side(), topic, stream_with_strength(1));
  bus::Writer<RegionPoses> strong(writer_side(), topic, stream_with_strength(2));
  ASSERT_TRUE(weak.wait_for_matched(1, kWait) && strong.wait_for_matched(1, kWait));
  ASSERT_TRUE(reader.wait_for_matched(2, kWait));
  for (uint64_t f = 0; f < 20; ++f) {
    strong.write(frame(f, 2));
    weak.write(frame(f, 1));
  }
  const auto got = take_stamps(reader, 20);
  EXPECT_EQ(got.count(2), 20u);
  EXPECT_EQ(got.count(1), 0u);
}

// A service restarted: its process (participant) goes, a new one writes with the same
// strength, and readers take it once they have seen the old one go.
TEST_P(Ownership, AWriterThatReplacesTheOwnerIsTaken) {
  const std::string topic = "own/replaced";
  bus::Reader<RegionPoses> reader(reader_side(), topic, bus::keep_all(exclusive_stream()));
  {
    bus::Participant process(test_options(GetParam().writer, partition()));
    bus::Writer<RegionPoses> first(process, topic, stream_with_strength(0));
    ASSERT_TRUE(first.wait_for_matched(1, kWait));
    for (uint64_t f = 0; f < 5; ++f) first.write(frame(f, 1));
    EXPECT_EQ(take_stamps(reader, 5).count(1), 5u);
    ASSERT_TRUE(first.wait_for_acknowledgments(kWait));
  }
  ASSERT_TRUE(wait_until([&] { return reader.matched() == 0; }, kWait));
  bus::Participant restarted(test_options(GetParam().writer, partition()));
  bus::Writer<RegionPoses> second(restarted, topic, stream_with_strength(0));
  ASSERT_TRUE(second.wait_for_matched(1, kWait));
  // The restarted writer is taken once the reader has let the old owner go, which a reader of
  // the other vendor can do a little after it has unmatched it (one CI run under load took one
  // of five frames written at once): the new writer writes until five of its frames are taken.
  std::multiset<int64_t> got;
  uint64_t f = 5;
  EXPECT_TRUE(wait_until(
      [&] {
        second.write(frame(f++, 2));
        while (auto s = reader.try_take()) got.insert(s->data.header.source_stamp_ns);
        return got.count(2) >= 5;
      },
      kWait))
      << got.count(2) << " of the restarted writer's " << f - 5 << " frames taken";
  EXPECT_EQ(got.count(1), 0u);
}

// A primary (its process) goes: readers take its standby, the weaker writer.
TEST_P(Ownership, TheWeakerWriterIsTakenOnceTheStrongerHasGone) {
  const std::string topic = "own/handover";
  bus::Reader<RegionPoses> reader(reader_side(), topic, bus::keep_all(exclusive_stream()));
  bus::Writer<RegionPoses> weak(writer_side(), topic, stream_with_strength(1));
  {
    bus::Participant primary(test_options(GetParam().writer, partition()));
    bus::Writer<RegionPoses> strong(primary, topic, stream_with_strength(2));
    ASSERT_TRUE(reader.wait_for_matched(2, kWait));
    ASSERT_TRUE(strong.wait_for_matched(1, kWait) && weak.wait_for_matched(1, kWait));
    for (uint64_t f = 0; f < 5; ++f) strong.write(frame(f, 2)), weak.write(frame(f, 1));
    EXPECT_EQ(take_stamps(reader, 5).count(2), 5u);
    ASSERT_TRUE(strong.wait_for_acknowledgments(kWait));
  }
  ASSERT_TRUE(wait_until([&] { return reader.matched() == 1; }, kWait));
  for (uint64_t f = 5; f < 10; ++f) weak.write(frame(f, 1));
  EXPECT_EQ(take_stamps(reader, 5).count(1), 5u);
}

// What each vendor learns of a remote writer's ownership from discovery.
TEST_P(Ownership, DiscoveryCarriesTheKindAndStrength) {
  const std::string topic = "own/discovered";
  bus::Writer<RegionPoses> remote(writer_side(), topic, stream_with_strength(7));
  bus::Reader<RegionPoses> reader(reader_side(), topic, bus::keep_all(exclusive_stream()));
  ASSERT_TRUE(reader.wait_for_matched(1, kWait));
  std::optional<bus::DiscoveredWriter> found;
  ASSERT_TRUE(wait_until(
      [&] {
        for (const auto& w : reader_side().discovered_writers())
          if (w.topic == topic) found = w;
        return found.has_value();
      },
      kWait));
  std::printf("discovered (%s): %s, strength %d\n", GetParam().name().c_str(),
              found->ownership == bus::Ownership::exclusive ? "exclusive" : "shared", found->ownership_strength);
  EXPECT_EQ(found->ownership, bus::Ownership::exclusive);
  EXPECT_EQ(found->ownership_strength, 7);
}

// A reader whose own participant has the weaker writer: the weaker's samples (delivered at
// once, in process) are taken until the stronger's first arrives over the network; from then
// on the stronger's are (how the two interleave in a take is the vendor's presentation order).
TEST_P(Ownership, ARemoteStrongerWriterTakesOverFromALocalWeakerOne) {
  const std::string topic = "own/local";
  bus::Reader<RegionPoses> reader(reader_side(), topic, bus::keep_all(exclusive_stream()));
  bus::Writer<RegionPoses> local(reader_side(), topic, stream_with_strength(1));
  bus::Writer<RegionPoses> remote(writer_side(), topic, stream_with_strength(2));
  ASSERT_TRUE(reader.wait_for_matched(2, kWait));
  ASSERT_TRUE(local.wait_for_matched(1, kWait) && remote.wait_for_matched(1, kWait));
  for (uint64_t f = 0; f < 20; ++f) remote.write(frame(f, 2)), local.write(frame(f, 1));
  std::vector<int64_t> order;
  wait_until(
      [&] {
        while (auto s = reader.try_take()) order.push_back(s->data.header.source_stamp_ns);
        return std::count(order.begin(), order.end(), 2) >= 20;
      },
      kWait);
  EXPECT_EQ(std::count(order.begin(), order.end(), 2), 20);
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, Ownership, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
