// The readers' side of a match, across vendors. A reader lists the writers it has matched by
// the same GUID the writer reports of itself and its samples carry; a ReaderMatchReporter
// tells that on status/matches, and a writer counts the readers that have listed it there
// (the start-up handshake against the loss of docs/interop.md, "Start-up loss").
#include <harness/bus_fixture.hpp>

#include <runtime/reader_matches.hpp>

#include <bus/reader.hpp>
#include <bus/topics.hpp>
#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>

namespace {

using namespace msk::testing;
using namespace std::chrono_literals;
namespace wire = msk::wire;
using msk::runtime::ReaderMatchReporter;
using msk::runtime::wait_for_readers_matched;

using ReaderMatchesOnBus = BusPairTest;

bool lists(const std::vector<bus::WriterGuid>& writers, const bus::WriterGuid& w) {
  return std::find(writers.begin(), writers.end(), w) != writers.end();
}

wire::RegionPoses frame(uint64_t index) {
  wire::RegionPoses p;
  p.subject = "phantom";
  p.header.frame_index = index;
  return p;
}

TEST_P(ReaderMatchesOnBus, AReaderListsTheWritersItHasMatchedByTheGuidTheirSamplesCarry) {
  bus::Reader<wire::RegionPoses> reader(reader_side(), bus::topics::regions, bus::QosProfile::stream);
  EXPECT_TRUE(reader.matched_writers().empty());
  std::optional<bus::WriterGuid> guid;
  {
    // A participant of its own, which goes with the writer: a Fast DDS reader does not notice
    // a Cyclone writer deleted inside a participant that lives on (docs/interop.md).
    bus::Participant writer_process(test_options(GetParam().writer, partition()));
    bus::Writer<wire::RegionPoses> writer(writer_process, bus::topics::regions, bus::QosProfile::stream);
    guid = writer.guid();
    EXPECT_NE(*guid, bus::WriterGuid{});
    ASSERT_TRUE(wait_until([&] { return lists(reader.matched_writers(), *guid); }, kWait))
        << "the reader never listed " << guid->to_string();
    EXPECT_EQ(reader.matched_writers().size(), 1u);
    std::optional<bus::Received<wire::RegionPoses>> got;
    ASSERT_TRUE(wait_until([&] { return writer.write(frame(1)), (got = reader.take(200ms)).has_value(); }, kWait));
    EXPECT_EQ(got->info.writer, *guid) << "the sample's writer " << got->info.writer.to_string();
  }
  EXPECT_TRUE(wait_until([&] { return !lists(reader.matched_writers(), *guid); }, kWait))
      << "the writer, deleted with its participant, is still listed";
}

TEST_P(ReaderMatchesOnBus, AWriterCountsTheReadersThatHaveToldTheyMatchedIt) {
  bus::Reader<wire::RegionPoses> wrapping(reader_side(), bus::topics::regions, bus::QosProfile::stream);
  bus::Reader<wire::RegionPoses> recorder(reader_side(), bus::topics::regions, bus::QosProfile::stream);
  bus::Reader<wire::JointCentres> joints(reader_side(), bus::topics::joints, bus::QosProfile::stream);
  ReaderMatchReporter wrapping_reports(reader_side(), "wrapping");
  ReaderMatchReporter recorder_reports(reader_side(), "recorder");
  wrapping_reports.watch(wrapping);
  recorder_reports.watch(recorder);
  recorder_reports.watch(joints);
  bus::Writer<wire::RegionPoses> poses(writer_side(), bus::topics::regions, bus::QosProfile::stream);
  bus::Writer<wire::JointCentres> centres(writer_side(), bus::topics::joints, bus::QosProfile::stream);
  EXPECT_EQ(wait_for_readers_matched(writer_side(), bus::topics::regions, poses.guid(), 2, kWait), 2u);
  // The reader of motion/joints has matched a writer too, but not of this topic.
  EXPECT_EQ(wait_for_readers_matched(writer_side(), bus::topics::regions, poses.guid(), 3, 300ms), 2u);
  EXPECT_EQ(wait_for_readers_matched(writer_side(), bus::topics::joints, centres.guid(), 1, kWait), 1u);
  // A writer of this topic the readers have not matched (another partition) is not listed.
  auto elsewhere_options = test_options(GetParam().writer, unique_partition());
  bus::Participant elsewhere(elsewhere_options);
  bus::Writer<wire::RegionPoses> stranger(elsewhere, bus::topics::regions, bus::QosProfile::stream);
  EXPECT_EQ(wait_for_readers_matched(writer_side(), bus::topics::regions, stranger.guid(), 1, 300ms), 0u);
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, ReaderMatchesOnBus, ::testing::ValuesIn(all_vendor_pairs()),
                         vendor_pair_name);

}  // namespace
