// The bridge's log of bad input: every report is counted by kind; at most `burst` lines of a
// kind are kept per one-second window, the rest summed up by take() in an "... and N more"
// line once the kind's window is over; last() is the newest message whether kept or not.
#include <viewer/problem_log.hpp>

#include <timing/clock.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

namespace {

using msk::viewer::ProblemLog;

// The windows are timed by a manual clock: the test moves it past a window, never sleeps.
void wait_out_the_window(msk::timing::ManualClock& clock) { clock.advance(std::chrono::milliseconds(1100)); }

bool is_summary(const std::string& line) { return line.rfind("... and ", 0) == 0; }

TEST(viewer_problem_log, EmptyAtFirst) {
  ProblemLog log;
  EXPECT_TRUE(log.take().empty());
  EXPECT_TRUE(log.counts().empty());
  EXPECT_EQ(log.last(), "");
}

TEST(viewer_problem_log, CountsEveryReportAndKeepsABurstPerKind) {
  msk::timing::ManualClock clock;
  ProblemLog log(3, clock.clock());
  for (int i = 0; i < 10; ++i) log.report("bad sample", "bad " + std::to_string(i));
  log.report("browser message", "garbage 0");
  log.report("browser message", "garbage 1");
  EXPECT_EQ(log.last(), "garbage 1");
  const auto counts = log.counts();
  ASSERT_EQ(counts.size(), 2u);
  EXPECT_EQ(counts.at("bad sample"), 10u);
  EXPECT_EQ(counts.at("browser message"), 2u);

  // Three lines of "bad sample" (the first ones) and both of "browser message", in order;
  // the seven only counted are summed up once the window is over, not yet.
  const auto lines = log.take();
  EXPECT_EQ(lines, (std::vector<std::string>{"bad 0", "bad 1", "bad 2", "garbage 0", "garbage 1"}));
  EXPECT_TRUE(log.take().empty()) << "take() empties the log";

  // Still within the same second: the burst is spent, so new reports are only counted.
  clock.advance(std::chrono::milliseconds(900));
  log.report("bad sample", "bad 10");
  log.report("bad sample", "bad 11");
  EXPECT_EQ(log.last(), "bad 11") << "last() is the newest message even when not kept";
  EXPECT_TRUE(log.take().empty());
  EXPECT_EQ(log.counts().at("bad sample"), 12u);

  wait_out_the_window(clock);
  const auto summary = log.take();
  ASSERT_EQ(summary.size(), 1u) << ::testing::PrintToString(summary);
  EXPECT_EQ(summary[0].rfind("... and 9 more", 0), 0u) << summary[0];
  EXPECT_NE(summary[0].find("bad sample"), std::string::npos) << summary[0];
  EXPECT_NE(summary[0].find("12 in all"), std::string::npos) << summary[0];
  EXPECT_TRUE(log.take().empty()) << "each report is summed up once";

  // A new window: the burst is back.
  for (int i = 0; i < 4; ++i) log.report("bad sample", "late " + std::to_string(i));
  EXPECT_EQ(log.take(), (std::vector<std::string>{"late 0", "late 1", "late 2"}));
  EXPECT_EQ(log.counts().at("bad sample"), 16u);
  EXPECT_EQ(log.counts().at("browser message"), 2u);
}

TEST(viewer_problem_log, DefaultBurstIsFiveAndZeroKeepsNothing) {
  msk::timing::ManualClock clock;
  ProblemLog five(5, clock.clock()), zero(0, clock.clock());
  for (int i = 0; i < 8; ++i) five.report("k", std::to_string(i));
  zero.report("k", "x");
  zero.report("k", "y");
  EXPECT_EQ(zero.last(), "y");
  EXPECT_EQ(five.take(), (std::vector<std::string>{"0", "1", "2", "3", "4"}));
  EXPECT_TRUE(zero.take().empty());
  wait_out_the_window(clock);
  auto lines = five.take();
  ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
  EXPECT_EQ(lines[0].rfind("... and 3 more", 0), 0u) << lines[0];
  lines = zero.take();
  ASSERT_EQ(lines.size(), 1u) << ::testing::PrintToString(lines);
  EXPECT_EQ(lines[0].rfind("... and 2 more", 0), 0u) << lines[0];
}

TEST(viewer_problem_log, ReportsFromManyThreadsAreAllCounted) {
  msk::timing::ManualClock clock;
  ProblemLog log(1, clock.clock());
  std::vector<std::thread> threads;
  threads.reserve(4);
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&log, t] {
      for (int i = 0; i < 1000; ++i) log.report(t % 2 ? "odd" : "even", "m");
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(log.counts().at("odd"), 2000u);
  EXPECT_EQ(log.counts().at("even"), 2000u);
  // Every report is either a kept line or, once the windows are over, in a summary.
  auto lines = log.take();
  wait_out_the_window(clock);
  const auto later = log.take();
  lines.insert(lines.end(), later.begin(), later.end());
  uint64_t kept = 0, summed = 0;
  for (const auto& line : lines) {
    if (line == "m") {
      ++kept;
    } else {
      ASSERT_TRUE(is_summary(line)) << line;
      summed += std::stoull(line.substr(8));
    }
  }
  EXPECT_GE(kept, 2u);
  EXPECT_EQ(kept + summed, 4000u);
}

}  // namespace
