// SnapshotBuffer: keeps the samples within its window of the newest, evicts the oldest
// past the byte cap (counted in evicted()), writes oldest first and empties itself; a
// window that is not positive is refused.
#include <recorder/bag_writer.hpp>
#include <recorder/recording.hpp>
#include <recorder/snapshot_buffer.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "recorder/recorder_test_support.hpp"
#include "support/temp_dir.hpp"

namespace {

using msk::recorder::RecorderError;
using msk::recorder::SnapshotBuffer;
using std::chrono::milliseconds;

constexpr int64_t ms = 1'000'000;

TEST(recorder_snapshot, NonPositiveWindowThrows) {
  EXPECT_THROW(SnapshotBuffer{std::chrono::nanoseconds(0)}, RecorderError);
  EXPECT_THROW(SnapshotBuffer{milliseconds(-5)}, RecorderError);
  EXPECT_NO_THROW(SnapshotBuffer{std::chrono::nanoseconds(1)});
}

TEST(recorder_snapshot, KeepsTheWindowOfTheNewest) {
  SnapshotBuffer buf(milliseconds(100));
  EXPECT_EQ(buf.size(), 0u);
  // Samples 10 ms apart: after the sample at t, those older than t - 100 ms are gone.
  for (uint32_t i = 0; i <= 50; ++i) {
    buf.push(recorder_test::sample(0, 1'000 * ms + i * 10 * ms, i, 10));
    const size_t within = std::min<size_t>(i, 10) + 1;  // t - 100 ms .. t inclusive
    ASSERT_EQ(buf.size(), within) << "after sample " << i;
    ASSERT_EQ(buf.bytes(), within * 10) << "after sample " << i;
    ASSERT_EQ(buf.evicted(), i + 1 - within) << "after sample " << i;
  }
  // A jump past the window leaves only the new sample.
  buf.push(recorder_test::sample(0, 5'000 * ms, 99, 10));
  EXPECT_EQ(buf.size(), 1u);
  EXPECT_EQ(buf.bytes(), 10u);
  EXPECT_EQ(buf.evicted(), 51u);
}

TEST(recorder_snapshot, ByteCapEvictsOldestFirst) {
  SnapshotBuffer buf(std::chrono::seconds(60), 1000);
  for (uint32_t i = 0; i < 4; ++i) buf.push(recorder_test::sample(0, (1 + i) * ms, i, 250));
  EXPECT_EQ(buf.size(), 4u);
  EXPECT_EQ(buf.bytes(), 1000u);
  EXPECT_EQ(buf.evicted(), 0u);
  buf.push(recorder_test::sample(0, 5 * ms, 4, 300));  // 1300 bytes: the two oldest go
  EXPECT_EQ(buf.size(), 3u);
  EXPECT_EQ(buf.bytes(), 800u);
  EXPECT_EQ(buf.evicted(), 2u);
  // One sample bigger than the cap is kept alone (the newest is never dropped).
  buf.push(recorder_test::sample(0, 6 * ms, 5, 5000));
  EXPECT_EQ(buf.size(), 1u);
  EXPECT_EQ(buf.bytes(), 5000u);
  EXPECT_EQ(buf.evicted(), 5u);

  msk::test_data::TempDir dir("msk-recorder-");
  {
    msk::recorder::BagWriter bag({.path = dir / "cap.mcap"});
    bag.add_stream(recorder_test::stream("motion/markers", "msk::MarkerFrame"));
    buf.write_to(bag);
  }
  const auto back = recorder_test::read_all({dir / "cap.mcap"});
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].sequence, 5u);
}

TEST(recorder_snapshot, WriteToWritesOldestFirstAndEmpties) {
  msk::test_data::TempDir dir("msk-recorder-");
  const auto path = dir / "snap.mcap";
  SnapshotBuffer buf(milliseconds(500));
  std::vector<msk::recorder::RecordedSample> pushed;
  msk::recorder::BagWriter bag({.path = path});
  const uint32_t a = bag.add_stream(recorder_test::stream("motion/markers", "msk::MarkerFrame", 1));
  const uint32_t b = bag.add_stream(recorder_test::stream("model/info", "msk::ModelInfo", 2));
  for (uint32_t i = 0; i < 100; ++i) {
    pushed.push_back(recorder_test::sample(i % 4 == 0 ? b : a, 2'000 * ms + i * 20 * ms, i + 1, 30 + i));
    buf.push(pushed.back());
  }
  // The last sample is at 3980 ms: those from 3480 ms on are kept (i = 74..99).
  ASSERT_EQ(buf.size(), 26u);
  EXPECT_EQ(buf.evicted(), 74u);
  buf.write_to(bag);
  EXPECT_EQ(buf.size(), 0u);
  EXPECT_EQ(buf.bytes(), 0u);
  EXPECT_EQ(bag.messages(), 26u);
  buf.write_to(bag);  // empty: writes nothing
  EXPECT_EQ(bag.messages(), 26u);
  bag.close();

  const auto back = recorder_test::read_all({path});
  ASSERT_EQ(back.size(), 26u);
  for (size_t k = 0; k < back.size(); ++k) {
    const auto& want = pushed[74 + k];
    EXPECT_EQ(back[k].sequence, want.sequence) << k;
    EXPECT_EQ(back[k].receive_ns, want.receive_ns) << k;
    EXPECT_EQ(back[k].cdr, want.cdr) << k;
    EXPECT_EQ(back[k].topic, want.stream == a ? "motion/markers" : "model/info") << k;
  }
}

TEST(recorder_snapshot, RefillsAfterWriting) {
  msk::test_data::TempDir dir("msk-recorder-");
  SnapshotBuffer buf(milliseconds(50));
  msk::recorder::BagWriter bag({.path = dir / "r.mcap"});
  bag.add_stream(recorder_test::stream("motion/markers", "msk::MarkerFrame"));
  for (uint32_t i = 0; i < 3; ++i) buf.push(recorder_test::sample(0, i * ms, i, 8));
  buf.write_to(bag);
  for (uint32_t i = 3; i < 5; ++i) buf.push(recorder_test::sample(0, i * ms, i, 8));
  EXPECT_EQ(buf.size(), 2u);
  EXPECT_EQ(buf.bytes(), 16u);
  buf.write_to(bag);
  bag.close();
  const auto back = recorder_test::read_all(bag.files());
  ASSERT_EQ(back.size(), 5u);
  for (uint32_t i = 0; i < 5; ++i) EXPECT_EQ(back[i].sequence, i);
}

}  // namespace
