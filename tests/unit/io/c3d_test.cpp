// C3D reader on the real Vicon Nexus walking trial: figures from ../shared/data/README.md and
// coordinates equal to an independent decoding of the bytes done here.
#include <io/c3d.hpp>

#include "motion_test_support.hpp"

#include <cstring>

namespace msk::io {
namespace {

/// Minimal independent decoding: little-endian words of the header, float32 LE at the data.
struct RawC3d {
  std::string bytes;
  uint16_t word(size_t k) const {  // 1-based header word
    return static_cast<uint16_t>(static_cast<uint8_t>(bytes[2 * (k - 1)]) |
                                 (static_cast<uint8_t>(bytes[2 * (k - 1) + 1]) << 8));
  }
  float f32(size_t at) const {
    float f = 0.0F;
    std::memcpy(&f, bytes.data() + at, 4);  // the test host is little-endian like the file
    return f;
  }
  size_t data_start() const { return (word(9) - 1U) * 512U; }
  size_t frame_bytes() const { return (word(2) * 4U + word(3)) * 4U; }  // float storage
  double coord(size_t frame, size_t marker, size_t k) const {
    return f32(data_start() + frame * frame_bytes() + marker * 16 + k * 4);
  }
};

class c3d_walking : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = test::data_file("vicon-walking/walking_1.c3d");
    if (path_.empty()) GTEST_FAIL() << "MSK_DATA_ROOT not set or dataset missing";
    raw_.bytes = test::slurp(path_);
    r_ = read_c3d(path_);
  }
  std::filesystem::path path_;
  RawC3d raw_;
  C3dReadResult r_;
};

TEST_F(c3d_walking, MatchesReadme) {
  EXPECT_EQ(r_.processor, C3dProcessor::intel);
  EXPECT_TRUE(r_.float_storage);
  EXPECT_LT(r_.point_scale, 0.0);
  EXPECT_EQ(r_.trial.marker_count(), 34);
  EXPECT_EQ(r_.trial.frame_rate_hz, 200.0);
  EXPECT_EQ(r_.trial.frame_count(), 1732);
  EXPECT_EQ(r_.point_units, "mm");
  EXPECT_EQ(r_.trial.first_frame, 1);
  for (const char* label : {"RASI", "LASI", "RPSI", "LPSI", "RTHU", "RTHD", "RTHL", "RTHC", "RFCL", "RFCM"})
    EXPECT_TRUE(r_.trial.marker_index(label).has_value()) << label;
  EXPECT_EQ(r_.trial.marker_names.front(), "RASI");
  EXPECT_TRUE(r_.warnings.empty()) << r_.warnings.front();
  EXPECT_NO_THROW(r_.trial.check());
}

TEST_F(c3d_walking, AnalogChannelsAreCountedAndSkipped) {
  EXPECT_EQ(r_.analog_channels, 37);
  EXPECT_EQ(r_.analog_samples_per_frame, 5);  // 1000 Hz analog / 200 Hz points
  EXPECT_EQ(r_.analog_rate_hz, 1000.0);
  // The header agrees: 185 analog values per frame; the data section fills the file exactly.
  EXPECT_EQ(raw_.word(3), 185);
  EXPECT_EQ(r_.data_start_byte, raw_.data_start());
  EXPECT_EQ(raw_.data_start() + 1732 * raw_.frame_bytes(), raw_.bytes.size());
}

TEST_F(c3d_walking, FirstFrameEqualsIndependentDecoding) {
  for (Eigen::Index m = 0; m < 34; ++m) {
    ASSERT_TRUE(r_.trial.is_valid(0, m));
    for (size_t k = 0; k < 3; ++k)
      EXPECT_EQ(r_.trial.position(0, m)[static_cast<Eigen::Index>(k)],
                raw_.coord(0, static_cast<size_t>(m), k) / 1000.0)
          << r_.trial.marker_names[static_cast<size_t>(m)] << " " << k;
  }
  EXPECT_EQ(r_.trial.times_s[0], 0.0);
}

TEST_F(c3d_walking, LaterFramesEqualIndependentDecoding) {
  const auto rfcl = static_cast<size_t>(*r_.trial.marker_index("RFCL"));
  for (size_t frame : {size_t{999}, size_t{1731}})  // frame 1000 and the last frame
    for (size_t k = 0; k < 3; ++k)
      EXPECT_EQ(r_.trial.position(static_cast<Eigen::Index>(frame),
                                  static_cast<Eigen::Index>(rfcl))[static_cast<Eigen::Index>(k)],
                raw_.coord(frame, rfcl, k) / 1000.0);
  EXPECT_DOUBLE_EQ(r_.trial.times_s[999], 999.0 / 200.0);
  // Positions are plausible lab coordinates (metres), far from the analog samples' range.
  EXPECT_LT(r_.trial.positions_m.cwiseAbs().maxCoeff(), 5.0);
}

TEST_F(c3d_walking, ParameterTableIsExposed) {
  const C3dParameter* labels = r_.parameter("point", "labels");
  ASSERT_NE(labels, nullptr);
  EXPECT_EQ(labels->type, C3dType::character);
  EXPECT_EQ(labels->dimensions, (std::vector<int>{30, 34}));
  EXPECT_EQ(labels->strings.size(), 34U);
  const C3dParameter* used = r_.parameter("ANALOG", "USED");
  ASSERT_NE(used, nullptr);
  EXPECT_EQ(used->numbers, (std::vector<double>{37}));
  EXPECT_EQ(describe(*r_.parameter("POINT", "RATE")), "POINT:RATE float32 [] = 200");
  EXPECT_EQ(r_.parameter("MANUFACTURER", "SOFTWARE")->strings.at(0), "Vicon Nexus");
  EXPECT_EQ(r_.parameter("POINT", "NOPE"), nullptr);
  // Nexus writes every residual as 0 ("processed, not measured"): all points stay valid.
  for (double res : r_.residuals_m) ASSERT_EQ(res, 0.0);
}

TEST_F(c3d_walking, InMemoryParseMatchesFileRead) {
  const auto* data = reinterpret_cast<const uint8_t*>(raw_.bytes.data());
  const C3dReadResult m =
      parse_c3d(std::span(data, raw_.bytes.size()), "walking-in-memory", C3dReadOptions{.keep_parameters = false});
  EXPECT_TRUE(m.parameters.empty());
  EXPECT_EQ(m.trial.source, "walking-in-memory");
  EXPECT_TRUE(m.trial.positions_m == r_.trial.positions_m);
}

}  // namespace
}  // namespace msk::io
