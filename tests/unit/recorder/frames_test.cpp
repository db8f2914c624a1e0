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
  }
  EXPECT_FALSE(sample_frame("msk::ServiceStatus", cdr({"s"}, 1)));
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
