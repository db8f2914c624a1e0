// Plain CDR (XCDR1) of the wire types through libs/cdr: every type's deterministic sample
// (wire/testing.hpp) comes back from decode(encode(x)) equal, at several sequence lengths;
// the bytes of small hand-built samples are the ones worked out by hand below (encapsulation
// header {0, 1, 0, 0}, padding counted from after the header and written as zeros, little
// endian); big-endian samples ({0, 0, 0, 0}) read right; and hostile bytes (every cut of a
// valid sample, a sequence length of 0xFFFFFFFF, an XCDR2 or parameter-list header, a boolean
// of 2) throw CdrError naming the byte, without a large allocation.
#include <cdr/stream.hpp>
#include <wire/cdr.hpp>
#include <wire/testing.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <new>
#include <span>
#include <string>
#include <utility>
#include <vector>

// The largest single allocation made while `g_watch` is set: a decoder that sizes a sequence
// from a hostile length before checking it shows up here even when the allocation succeeds.
namespace {
std::atomic<bool> g_watch{false};
std::atomic<size_t> g_largest{0};
}  // namespace

// Out of line, so that the compiler does not pair an inlined free() with operator new.
[[gnu::noinline]] void* operator new(size_t n) {
  if (g_watch.load(std::memory_order_relaxed) && n > g_largest.load(std::memory_order_relaxed)) g_largest = n;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](size_t n) { return operator new(n); }
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, size_t) noexcept { std::free(p); }

namespace {

using msk::cdr::CdrError;
using msk::cdr::decode;
using msk::cdr::encode;
using msk::wire::testing::make_sample;
using Bytes = std::vector<std::byte>;

Bytes bytes_of(std::initializer_list<int> values) {
  Bytes out;
  for (int v : values) out.push_back(static_cast<std::byte>(v));
  return out;
}

void append(Bytes& out, std::initializer_list<int> values) {
  for (int v : values) out.push_back(static_cast<std::byte>(v));
}

/// The 8 bytes of `v` (an IEEE 754 double), least significant first.
void append_double_le(Bytes& out, double v) {
  uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  for (int k = 0; k < 8; ++k) out.push_back(static_cast<std::byte>((bits >> (8 * k)) & 0xff));
}

void append_double_be(Bytes& out, double v) {
  uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  for (int k = 7; k >= 0; --k) out.push_back(static_cast<std::byte>((bits >> (8 * k)) & 0xff));
}

/// `b` as hex, two digits a byte, so that failures show the bytes.
std::string hex(const Bytes& b) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::byte x : b) {
    const auto v = static_cast<unsigned>(x);
    out += digits[v >> 4];
    out += digits[v & 15];
    out += ' ';
  }
  return out;
}

/// Leaves freed heap blocks of the sizes an encoder's buffer takes full of 0xA5, so padding
/// that is skipped instead of written shows up as 0xA5 in the next encoding.
void dirty_the_heap() {
  // Through a volatile pointer, so that the compiler cannot drop the memset with the block.
  static void (*volatile release)(void*) = std::free;
  std::vector<void*> blocks;
  for (size_t n : {64, 100, 128, 200, 256, 400, 512, 800, 1024})
    for (int k = 0; k < 4; ++k) {
      void* p = std::malloc(n);
      std::memset(p, 0xA5, n);
      blocks.push_back(p);
    }
  for (void* p : blocks) release(p);
}

/// The CdrError `f` throws; fails the test when it throws nothing or something else.
template <class F>
std::string cdr_error_of(F&& f) {
  try {
    f();
  } catch (const CdrError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a CdrError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no error";
  return {};
}

// ---- round trips over every sample factory ----

template <class T>
class cdr_every_wire_type : public ::testing::Test {};

using AllWireTypes = ::testing::Types<MSK_WIRE_TOPIC_TYPES, msk::wire::Vec3, msk::wire::Pose, msk::wire::Landmark,
                                      msk::wire::FrameHeader, msk::wire::RegionPose, msk::wire::JointCentre,
                                      msk::wire::Obstacle, msk::wire::PathPoint, msk::wire::LineOfActionDef,
                                      msk::wire::WrappedLine, msk::wire::DeformationDiagnostics>;
TYPED_TEST_SUITE(cdr_every_wire_type, AllWireTypes);

TYPED_TEST(cdr_every_wire_type, DecodeOfEncodeIsTheSample) {
  for (uint32_t seed : {0u, 1u, 7u, 1000u})
    for (size_t bulk : {0u, 1u, 3u, 17u}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + ", bulk " + std::to_string(bulk));
      const auto sample = make_sample<TypeParam>(seed, bulk);
      const Bytes bytes = encode(sample);
      ASSERT_GE(bytes.size(), 4u);
      EXPECT_EQ(bytes[0], std::byte{0x00});
      EXPECT_EQ(bytes[1], std::byte{0x01});  // little endian plain CDR
      EXPECT_EQ(decode<TypeParam>(bytes), sample);
      EXPECT_EQ(hex(encode(decode<TypeParam>(bytes))), hex(bytes));
    }
}

TYPED_TEST(cdr_every_wire_type, EveryCutOfTheSampleThrowsCdrErrorNamingTheByte) {
  const Bytes bytes = encode(make_sample<TypeParam>(3, 2));
  for (size_t n = 0; n < bytes.size(); ++n) {
    SCOPED_TRACE("first " + std::to_string(n) + " of " + std::to_string(bytes.size()) + " bytes");
    const std::string what = cdr_error_of([&] { (void)decode<TypeParam>(std::span(bytes).first(n)); });
    EXPECT_NE(what.find("at byte "), std::string::npos) << what;
  }
}

TEST(cdr_strings, StringsWithANulInsideComeBackWhole) {
  msk::wire::Landmark l;
  l.name = std::string("a\0b", 3);
  EXPECT_EQ(decode<msk::wire::Landmark>(encode(l)).name, l.name);
}

// ---- bytes worked out by hand ----

/// Landmark{"left_knee", (1.5, -2, 0.25), true}: a string, then a Vec3 of doubles aligned to
/// 8 counting from after the header, then a boolean. (Padding past the first 16 bytes of the
/// buffer: those a reused heap block may hold zeros in anyway.)
msk::wire::Landmark small_landmark() {
  msk::wire::Landmark l;
  l.name = "left_knee";
  l.position = {1.5, -2.0, 0.25};
  l.is_motion_landmark = true;
  return l;
}

TEST(cdr_bytes, LandmarkPadsItsVec3ToEightAfterTheHeader) {
  // clang-format off
  Bytes expected = bytes_of({0x00, 0x01, 0x00, 0x00,  // encapsulation: plain CDR, little endian
                             0x0A, 0x00, 0x00, 0x00,  // name: 10 bytes, the NUL included
                             'l', 'e', 'f', 't', '_', 'k', 'n', 'e', 'e', 0x00,
                             0x00, 0x00});            // pad: 14 -> 16 after the header (18 -> 20 from the start)
  // clang-format on
  append(expected, {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xF8, 0x3F});  // x = 1.5
  append(expected, {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xC0});  // y = -2
  append(expected, {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xD0, 0x3F});  // z = 0.25
  append(expected, {0x01});                                            // is_motion_landmark
  ASSERT_EQ(expected.size(), 45u);
  dirty_the_heap();
  EXPECT_EQ(hex(encode(small_landmark())), hex(expected));
  EXPECT_EQ(decode<msk::wire::Landmark>(expected), small_landmark());
}

/// MarkerFrame{"S01_walk", {7, -1, 2}, [1.0f], [true, false]}.
msk::wire::MarkerFrame small_marker_frame() {
  msk::wire::MarkerFrame m;
  m.subject = "S01_walk";
  m.header = {.frame_index = 7, .source_stamp_ns = -1, .model_revision = 2};
  m.positions = {1.0f};
  m.valid = {true, false};
  return m;
}

TEST(cdr_bytes, MarkerFramePadsItsFrameHeaderAndWritesLittleEndian) {
  // clang-format off
  Bytes expected = bytes_of({0x00, 0x01, 0x00, 0x00,                          // header
                             0x09, 0x00, 0x00, 0x00,                          // subject: 9 bytes
                             'S', '0', '1', '_', 'w', 'a', 'l', 'k', 0x00,
                             0x00, 0x00, 0x00,                                // pad 13 -> 16
                             0x07, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // frame_index 7
                             0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,  // source_stamp_ns -1
                             0x02, 0x00, 0x00, 0x00,                          // model_revision 2
                             0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3F,  // positions [1.0f]
                             0x02, 0x00, 0x00, 0x00, 0x01, 0x00});            // valid [true, false]
  // clang-format on
  ASSERT_EQ(expected.size(), 54u);
  dirty_the_heap();
  EXPECT_EQ(hex(encode(small_marker_frame())), hex(expected));
  EXPECT_EQ(decode<msk::wire::MarkerFrame>(expected), small_marker_frame());
}

TEST(cdr_bytes, ScalingRequestPadsTheIntegerAfterAString) {
  msk::wire::ScalingRequest r;
  r.subject = "S01_walk";
  r.request_id = 0x01020304;
  r.method = "";
  r.multi_resolution = true;
  // clang-format off
  const Bytes expected = bytes_of({0x00, 0x01, 0x00, 0x00,        // header
                                   0x09, 0x00, 0x00, 0x00,        // subject: 9 bytes
                                   'S', '0', '1', '_', 'w', 'a', 'l', 'k', 0x00,
                                   0x00, 0x00, 0x00,              // pad 13 -> 16
                                   0x04, 0x03, 0x02, 0x01,        // request_id
                                   0x01, 0x00, 0x00, 0x00, 0x00,  // method "": just the NUL
                                   0x01});                        // multi_resolution
  // clang-format on
  dirty_the_heap();
  EXPECT_EQ(hex(encode(r)), hex(expected));
  EXPECT_EQ(decode<msk::wire::ScalingRequest>(expected), r);
}

TEST(cdr_bytes, BigEndianLandmarkReads) {
  // clang-format off
  Bytes be = bytes_of({0x00, 0x00, 0x00, 0x00,  // encapsulation: plain CDR, big endian
                       0x00, 0x00, 0x00, 0x0A,  // name: 10 bytes
                       'l', 'e', 'f', 't', '_', 'k', 'n', 'e', 'e', 0x00,
                       0x00, 0x00});            // pad 14 -> 16
  // clang-format on
  append_double_be(be, 1.5);
  append_double_be(be, -2.0);
  append_double_be(be, 0.25);
  append(be, {0x01});
  EXPECT_EQ(decode<msk::wire::Landmark>(be), small_landmark());
}

TEST(cdr_bytes, BigEndianMarkerFrameReads) {
  // clang-format off
  const Bytes be = bytes_of({0x00, 0x00, 0x00, 0x00,                          // header
                             0x00, 0x00, 0x00, 0x09,                          // subject: 9 bytes
                             'S', '0', '1', '_', 'w', 'a', 'l', 'k', 0x00,
                             0x00, 0x00, 0x00,                                // pad 13 -> 16
                             0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x07,  // frame_index
                             0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,  // source_stamp_ns
                             0x00, 0x00, 0x00, 0x02,                          // model_revision
                             0x00, 0x00, 0x00, 0x01, 0x3F, 0x80, 0x00, 0x00,  // positions
                             0x00, 0x00, 0x00, 0x02, 0x01, 0x00});            // valid
  // clang-format on
  EXPECT_EQ(decode<msk::wire::MarkerFrame>(be), small_marker_frame());
}

TEST(cdr_bytes, LittleEndianDoubleHelperAgreesWithTheEncoder) {
  // The hand-written doubles above, cross-checked against the helper that builds them.
  Bytes v = bytes_of({0x00, 0x01, 0x00, 0x00});
  append_double_le(v, 1.5);
  append_double_le(v, -2.0);
  append_double_le(v, 0.25);
  EXPECT_EQ(hex(encode(msk::wire::Vec3{1.5, -2.0, 0.25})), hex(v));
}

// ---- hostile bytes ----

/// `prefix` followed by a sequence length of 0xFFFFFFFF and nothing else.
Bytes with_huge_length(Bytes prefix) {
  append(prefix, {0xFF, 0xFF, 0xFF, 0xFF});
  return prefix;
}

template <class T>
void expect_huge_length_refused(const Bytes& bytes) {
  g_largest = 0;
  g_watch = true;
  const std::string what = cdr_error_of([&] { (void)decode<T>(bytes); });
  g_watch = false;
  EXPECT_NE(what.find("at byte "), std::string::npos) << what;
  EXPECT_LT(g_largest.load(), size_t{4096}) << "allocated before checking the length";
}

TEST(cdr_hostile, SequenceLengthOfAllOnesThrowsWithoutAllocating) {
  // FibreSet: subject "", muscle "", header (8 + 8 + 4), fibre_count, segment_count, points.
  // clang-format off
  Bytes fibres = bytes_of({0x00, 0x01, 0x00, 0x00,
                           0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,    // subject "", pad
                           0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00});  // muscle "", pad
  // clang-format on
  fibres.resize(fibres.size() + 8 + 8 + 4 + 4 + 4, std::byte{0});
  {
    SCOPED_TRACE("FibreSet.points (floats)");
    expect_huge_length_refused<msk::wire::FibreSet>(with_huge_length(fibres));
  }
  {
    SCOPED_TRACE("MarkerSet.names (strings)");
    expect_huge_length_refused<msk::wire::MarkerSet>(
        with_huge_length(bytes_of({0x00, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00})));
  }
  {
    SCOPED_TRACE("RegionPoses.poses (structs)");
    Bytes poses = bytes_of({0x00, 0x01, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00});
    poses.resize(poses.size() + 8 + 8 + 4, std::byte{0});
    expect_huge_length_refused<msk::wire::RegionPoses>(with_huge_length(poses));
  }
  {
    SCOPED_TRACE("MarkerFrame.valid (booleans)");
    Bytes frame = encode(small_marker_frame());
    frame.resize(frame.size() - 6);  // drop valid
    expect_huge_length_refused<msk::wire::MarkerFrame>(with_huge_length(frame));
  }
}

TEST(cdr_hostile, EncapsulationsOtherThanPlainCdrThrow) {
  Bytes sample = encode(small_landmark());
  for (auto [b0, b1] : {std::pair{0x00, 0x07},     // XCDR2 little endian
                        std::pair{0x00, 0x06},     // XCDR2 big endian
                        std::pair{0x00, 0x03},     // XCDR1 parameter list (mutable)
                        std::pair{0x00, 0x09},     // XCDR2 delimited
                        std::pair{0x01, 0x01}}) {  // not an encapsulation at all
    SCOPED_TRACE(std::to_string(b0) + "," + std::to_string(b1));
    sample[0] = static_cast<std::byte>(b0);
    sample[1] = static_cast<std::byte>(b1);
    const std::string what = cdr_error_of([&] { (void)decode<msk::wire::Landmark>(sample); });
    EXPECT_NE(what.find("at byte "), std::string::npos) << what;
  }
}

TEST(cdr_hostile, BooleanOfTwoThrows) {
  Bytes landmark = encode(small_landmark());
  landmark.back() = std::byte{0x02};  // is_motion_landmark
  std::string what = cdr_error_of([&] { (void)decode<msk::wire::Landmark>(landmark); });
  EXPECT_NE(what.find("at byte "), std::string::npos) << what;
  EXPECT_NE(what.find("boolean"), std::string::npos) << what;

  Bytes frame = encode(small_marker_frame());
  frame.back() = std::byte{0x02};  // valid[1], one of a sequence
  what = cdr_error_of([&] { (void)decode<msk::wire::MarkerFrame>(frame); });
  EXPECT_NE(what.find("at byte "), std::string::npos) << what;
}

TEST(cdr_hostile, StringLongerThanTheBytesLeftThrows) {
  const Bytes landmark = bytes_of({0x00, 0x01, 0x00, 0x00, 0x00, 0x00, 0x00, 0x10, 'a', 'b'});
  const std::string what = cdr_error_of([&] { (void)decode<msk::wire::Landmark>(landmark); });
  EXPECT_NE(what.find("at byte "), std::string::npos) << what;
}

}  // namespace
