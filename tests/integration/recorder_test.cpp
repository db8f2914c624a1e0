// The recorder end to end on the bus: every wire type recorded from one vendor's writers by
// the other vendor's recorder, then played back; the bytes, counts and order per writer
// checked against the originals, and the replay's inter-sample timing shown.
#include "recorder_test_support.hpp"

#include <recorder/recording.hpp>

#include <recorder_node/player.hpp>
#include <recorder_node/recorder_node.hpp>

#include <support/temp_dir.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <thread>

namespace {

using namespace msk::testing;
using namespace msk::recorder;
using msk::recorder::testing::ByteLog;
using msk::recorder::testing::Publishers;
using msk::recorder::testing::recorded_log;
using msk::recorder::testing::Tap;

using RecorderOnBus = BusPairTest;

constexpr int kRounds = 12;

TEST_P(RecorderOnBus, EveryTypeRecordedAndReplayedByteForByte) {
  msk::test_data::TempDir dir("recorder");
  const auto file = dir / "all_types.mcap";
  Publishers pubs(writer_side());
  bus::Participant second_writer(test_options(GetParam().writer, partition()));
  pubs.add_second_marker_writer(second_writer);
  Tap tap(reader_side(), pubs.topics());

  bus::Participant recorder_side(test_options(GetParam().reader, partition()));
  Recorder recorder(recorder_side, RecorderOptions{.bag = {.path = file, .chunk_size = uint64_t{16} * 1024},
                                                   .discovery_period = std::chrono::milliseconds(20),
                                                   .publish_status = false});
  ASSERT_TRUE(recorder.wait_for_topics(pubs.topics().size(), kWait)) << recorder.counters().topics << " topics";
  // Both sides matched, so no first sample of a volatile topic is lost to discovery.
  ASSERT_TRUE(pubs.wait_for_readers(2, kWait)) << pubs.unmatched(2);  // the tap and the recorder
  ASSERT_TRUE(tap.wait_for_writers(pubs.writers(), kWait));
  ASSERT_TRUE(wait_until([&] { return recorder.counters().matched_writers >= pubs.writers(); }, kWait));

  const size_t total = pubs.publish_rounds(kRounds);
  ASSERT_TRUE(tap.wait_for(total, kWait)) << tap.count() << " of " << total << " at the tap";
  ASSERT_TRUE(recorder.wait_for_written(total, kWait)) << recorder.counters().written << " of " << total;
  recorder.stop();
  EXPECT_FALSE(recorder.error().has_value());
  EXPECT_EQ(recorder.counters().dropped, 0u);

  // The file holds exactly what the writers sent, per writer and in order.
  std::vector<int64_t> log_times;
  const ByteLog recorded = recorded_log(recorder.files(), &log_times);
  EXPECT_EQ(recorded.total(), total);
  EXPECT_TRUE(recorded.same_streams_as(tap.log())) << recorded.difference(tap.log());

  // The stored QoS: reliability and durability as the writers announced them.
  for (const auto& s : describe_recording(recorder.files()).streams) {
    EXPECT_EQ(s.qos.reliability, bus::Reliability::reliable) << s.topic;
    EXPECT_EQ(s.qos.durability == bus::Durability::transient_local, Publishers::is_model_topic(s.topic)) << s.topic;
    EXPECT_NE(s.writer, bus::WriterGuid{}) << s.topic;
    // History as discovery tells it: Cyclone announces it (keep-all here); Fast DDS neither
    // announces it nor reads it (-1); Cyclone shows a Fast DDS writer with its default keep-last 1.
    if (GetParam().reader == bus::Vendor::fastdds) {
      EXPECT_EQ(s.qos.history_depth, -1) << s.topic;
    } else if (GetParam().writer == bus::Vendor::cyclone) {
      EXPECT_EQ(s.qos.history_depth, 0) << s.topic;
    }
  }

  // Replay through the writer side's vendor to a consumer on the reader side's.
  const auto replay_partition = unique_partition();
  bus::Participant player_side(test_options(GetParam().writer, replay_partition));
  bus::Participant consumer_side(test_options(GetParam().reader, replay_partition));
  Tap consumer(consumer_side, pubs.topics());
  Player player(player_side, recorder.files(), PlayOptions{.wait_for_readers = kWait});
  ASSERT_TRUE(consumer.wait_for_writers(pubs.writers(), kWait));
  const PlayReport report = player.play();
  EXPECT_EQ(report.unmatched_writers, 0u);
  EXPECT_EQ(report.published, total);
  EXPECT_EQ(report.writers, pubs.topics().size() + 1);  // one per original writer
  ASSERT_TRUE(consumer.wait_for(total, kWait)) << consumer.count() << " of " << total << " replayed";
  EXPECT_TRUE(consumer.log().same_streams_as(recorded)) << consumer.log().difference(recorded);

  // Timing at rate 1: the gaps between consecutive timed samples as recorded and as replayed.
  const std::vector<double> errors = consumer.log().gap_errors_ns(recorded);
  ASSERT_GT(errors.size(), static_cast<size_t>(kRounds));
  std::vector<double> sorted = errors;
  std::sort(sorted.begin(), sorted.end());
  const double p50 = sorted[sorted.size() / 2], p90 = sorted[sorted.size() * 9 / 10];
  std::printf("replay gap error over %zu gaps: p50 %.3f ms, p90 %.3f ms, max %.3f ms; player p99 %.3f ms\n",
              sorted.size(), p50 * 1e-6, p90 * 1e-6, sorted.back() * 1e-6, report.timing_error_p99_ns * 1e-6);
  // Shown, not asserted: real-time accuracy depends on the machine's load, so it is measured
  // by bench/recorder/replay_bench.cpp; the schedule itself is checked on a manual clock
  // (recorder_features_test, ThePlayerKeepsTheRecordedTimingScaledByTheRate).
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, RecorderOnBus, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
