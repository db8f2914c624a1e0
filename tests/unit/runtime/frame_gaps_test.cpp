// The frames an input stream skipped, counted per stream from the frame indices, the frame
// file that tells a restarted process where the one before stopped and how many readers it
// had, and the gate that holds the new process's output until they are back.
#include <runtime/frame_gaps.hpp>

#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

namespace {

using msk::runtime::FrameGaps;
using msk::runtime::LastFrameFile;
using msk::runtime::ResumeGate;

TEST(FrameGaps, CountsTheIndicesSkippedPerStream) {
  FrameGaps gaps;
  EXPECT_EQ(gaps.saw("a", 10), 0u);  // the first frame of a stream skips nothing
  EXPECT_EQ(gaps.saw("a", 11), 0u);
  EXPECT_EQ(gaps.saw("a", 15), 3u);  // 12, 13, 14
  EXPECT_EQ(gaps.saw("b", 0), 0u);
  EXPECT_EQ(gaps.saw("b", 2), 1u);
  EXPECT_EQ(gaps.missed(), 4u);
}

TEST(FrameGaps, OlderAndRepeatedIndicesSkipNothing) {
  FrameGaps gaps;
  gaps.saw("a", 5);
  EXPECT_EQ(gaps.saw("a", 5), 0u);  // a failover resend
  EXPECT_EQ(gaps.saw("a", 1), 0u);  // a looped replay starting again
  EXPECT_EQ(gaps.saw("a", 7), 1u);  // 6: counted from the newest seen
  EXPECT_EQ(gaps.missed(), 1u);
}

TEST(FrameGaps, ARestartCountsFromWhereThePreviousProcessStopped) {
  FrameGaps gaps(99);
  EXPECT_EQ(gaps.saw("a", 150), 50u);  // 100..149
  EXPECT_EQ(gaps.saw("b", 100), 0u);
  EXPECT_EQ(gaps.saw("c", 20), 0u);  // a new stream from the start: nothing skipped
  EXPECT_EQ(gaps.missed(), 50u);
}

struct TempFile {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("msk_frame_" + std::to_string(::getpid()) + ".frame");
  ~TempFile() { std::filesystem::remove(path); }
};

TEST(LastFrameFile, TheNextProcessReadsTheLastFrameStored) {
  TempFile f;
  {
    LastFrameFile first(f.path);
    EXPECT_FALSE(first.previous().has_value());
    first.store(123456);
    first.store(7);  // shorter: the whole text is overwritten
  }
  LastFrameFile second(f.path);
  ASSERT_TRUE(second.previous().has_value());
  EXPECT_EQ(*second.previous(), 7u);
  EXPECT_EQ(second.previous_readers(), 0u);
  second.store(18446744073709551615ull, 3);
  const LastFrameFile third(f.path);
  EXPECT_EQ(*third.previous(), 18446744073709551615ull);
  EXPECT_EQ(third.previous_readers(), 3u);
}

TEST(LastFrameFile, AnythingElseInTheFileIsNoFrame) {
  TempFile f;
  std::ofstream(f.path) << "not a frame";
  EXPECT_FALSE(LastFrameFile(f.path).previous().has_value());
  std::ofstream(f.path) << "00000000000000000042 x1";  // a frame, no reader count
  EXPECT_EQ(LastFrameFile(f.path).previous(), 42u);
  EXPECT_FALSE(LastFrameFile(f.path).previous_readers().has_value());
  EXPECT_THROW(LastFrameFile("/nonexistent/dir/x.frame"), std::runtime_error);
  LastFrameFile none;
  none.store(3);  // no file: nothing happens
  EXPECT_FALSE(none.previous().has_value());
}

TEST(ResumeGate, OpensWhenThePreviousReadersAreBackOrTheLimitHasPassed) {
  auto now = std::chrono::steady_clock::time_point{};
  const auto clock = [&] { return now; };
  ResumeGate gate(2, std::chrono::milliseconds(500), clock);
  EXPECT_FALSE(gate.open(0));
  EXPECT_FALSE(gate.open(1));
  EXPECT_FALSE(gate.is_open());
  EXPECT_TRUE(gate.open(2));
  EXPECT_TRUE(gate.is_open());
  EXPECT_TRUE(gate.open(0));  // stays open when a reader leaves afterwards

  ResumeGate late(3, std::chrono::milliseconds(500), clock);
  now += std::chrono::milliseconds(499);
  EXPECT_FALSE(late.open(1));
  now += std::chrono::milliseconds(1);
  EXPECT_TRUE(late.open(1));  // a reader that never comes back holds it no longer

  EXPECT_TRUE(ResumeGate(std::nullopt, std::chrono::milliseconds(500), clock).open(0));  // no previous process
  EXPECT_TRUE(ResumeGate(0, std::chrono::milliseconds(500), clock).open(0));
}

}  // namespace
