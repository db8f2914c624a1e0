// The frame index and instance of a per-frame sample, read from its CDR bytes: both byte
// orders, the types with one and two key strings, and hostile bytes (short, a string length
// past the end) that give no frame rather than a read past the sample.
#include <recorder/frames.hpp>

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

namespace {

using msk::recorder::sample_frame;

/// XCDR1: encapsulation header, strings (length with the NUL, 4-aligned), then the uint64
/// frame index aligned to 8 (from the end of the header).
std::vector<std::byte> cdr(const std::vector<std::string>& keys, uint64_t frame, bool little = true) {
  std::vector<std::byte> out{std::byte{0}, std::byte{little ? uint8_t(1) : uint8_t(0)}, std::byte{0}, std::byte{0}};
  auto put = [&](uint64_t v, size_t n) {
    while ((out.size() - 4) % n) out.push_back(std::byte{0});
    for (size_t i = 0; i < n; ++i) out.push_back(std::byte(uint8_t(v >> (8 * (little ? i : n - 1 - i)))));
  };
  for (const auto& k : keys) {
    put(k.size() + 1, 4);
    for (char c : k) out.push_back(std::byte(c));
    out.push_back(std::byte{0});
  }
  put(frame, 8);
  put(12345, 8);  // source stamp
  return out;
}

TEST(SampleFrame, ReadsTheInstanceAndFrameOfEveryFrameStreamType) {
  for (const char* type : {"msk::MarkerFrame", "msk::RegionPoses", "msk::JointCentres"}) {
    const auto f = sample_frame(type, cdr({"subject01"}, 4711));
    ASSERT_TRUE(f) << type;
    EXPECT_EQ(f->instance, "subject01");
    EXPECT_EQ(f->frame_index, 4711u);
  }
  for (const char* type : {"msk::LineOfActionPaths", "msk::DeformedMesh", "msk::FibreSet"}) {
    const auto f = sample_frame(type, cdr({"s", "psoas_r"}, 1ull << 40, false));
    ASSERT_TRUE(f) << type;
    EXPECT_EQ(f->instance, "s/psoas_r");
    EXPECT_EQ(f->frame_index, 1ull << 40);
    EXPECT_EQ(f->source_stamp_ns, 12345);
  }
  EXPECT_FALSE(sample_frame("msk::ServiceStatus", cdr({"s"}, 1)));
}

TEST(SampleFrame, ACutOffStampGivesTheFrameWithoutIt) {
  auto bytes = cdr({"s"}, 7);
  bytes.resize(bytes.size() - 1);
  const auto f = sample_frame("msk::RegionPoses", bytes);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->frame_index, 7u);
  EXPECT_FALSE(f->source_stamp_ns);
}

TEST(FrameLatency, MedianAndNearestRankP99) {
  std::vector<double> l;
  for (int i = 200; i >= 1; --i) l.push_back(i * 1e-3);  // 1..200 ms, reversed
  const auto s = msk::recorder::summarise_latency(l);
  EXPECT_EQ(s.samples, 200u);
  EXPECT_DOUBLE_EQ(s.median_s, 100e-3);  // rank ceil(0.5 * 200) = 100
  EXPECT_DOUBLE_EQ(s.p99_s, 198e-3);     // rank ceil(0.99 * 200) = 198
  EXPECT_DOUBLE_EQ(s.max_s, 200e-3);
  std::vector<double> none;
  EXPECT_EQ(msk::recorder::summarise_latency(none).samples, 0u);
}

TEST(SampleFrame, HostileBytesGiveNoFrame) {
  auto good = cdr({"s", "m"}, 9);
  for (size_t n = 0; n + 16 <= good.size(); ++n)  // every cut before the frame index ends
    EXPECT_FALSE(sample_frame("msk::DeformedMesh", std::span(good).first(n))) << n << " bytes";
  auto huge = good;
  huge[4] = std::byte{0xff}, huge[5] = std::byte{0xff}, huge[6] = std::byte{0xff}, huge[7] = std::byte{0x7f};
  EXPECT_FALSE(sample_frame("msk::DeformedMesh", huge));
  auto empty = good;
  std::memset(&empty[4], 0, 4);  // a string of length 0 (no NUL) is not CDR
  EXPECT_FALSE(sample_frame("msk::DeformedMesh", empty));
}

}  // namespace
