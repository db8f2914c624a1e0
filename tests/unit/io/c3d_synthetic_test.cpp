// C3D reader on synthetic files from the test-only writer: every processor (Intel, DEC, MIPS)
// and storage (float, scaled int16), gaps, residuals, analog skipping, LABELS2, long trials.
#include <io/c3d.hpp>

#include "c3d_test_writer.hpp"
#include "motion_test_support.hpp"

#include <cmath>
#include <ostream>

namespace msk::io {
namespace {

using test::SynthC3d;

SynthC3d make_synth(uint8_t proc, bool float_storage, int frames = 5) {
  SynthC3d s;
  s.processor = proc;
  s.float_storage = float_storage;
  s.labels = {"A", "B", "C"};
  s.frames = frames;
  for (int f = 0; f < frames; ++f)
    for (int m = 0; m < 3; ++m)
      s.points.push_back({100.5 + 10.0 * f + m, -200.25 - f, 1000.0 + 0.125 * m, (5 << 8) | 7});
  if (frames > 2) s.points[2 * 3 + 1][3] = -1.0;  // frame 2, marker B: a gap
  return s;
}

C3dReadResult parse(const test::BuiltC3d& b, const C3dReadOptions& o = {}) {
  return parse_c3d(std::span(b.bytes.data(), b.bytes.size()), "synthetic.c3d", o);
}

/// The coordinate (metres) the reader must produce for a value the writer was given (mm).
double expected_m(const SynthC3d& s, double v_mm) {
  if (s.float_storage) return static_cast<double>(static_cast<float>(v_mm)) / 1000.0;
  const double scale = static_cast<double>(static_cast<float>(s.scale));  // POINT:SCALE is a float
  return static_cast<double>(std::lround(v_mm / s.scale)) * scale / 1000.0;
}

struct Format {
  uint8_t processor;
  bool float_storage;
};

std::ostream& operator<<(std::ostream& os, const Format& c) {
  return os << static_cast<int>(c.processor) << (c.float_storage ? " float" : " int");
}

class c3d_formats : public ::testing::TestWithParam<Format> {};

TEST_P(c3d_formats, PointsGapsResidualsAndAnalogSkip) {
  const Format fmt = GetParam();
  const SynthC3d s = make_synth(fmt.processor, fmt.float_storage);
  const C3dReadResult r = parse(test::build_c3d(s));
  EXPECT_EQ(static_cast<int>(r.processor), fmt.processor);
  EXPECT_EQ(r.float_storage, fmt.float_storage);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  ASSERT_EQ(r.trial.frame_count(), 5);
  ASSERT_EQ(r.trial.marker_count(), 3);
  EXPECT_EQ(r.trial.marker_names, s.labels);
  EXPECT_EQ(r.trial.frame_rate_hz, 100.0);
  EXPECT_EQ(r.analog_channels, 2);
  EXPECT_EQ(r.analog_samples_per_frame, 3);
  EXPECT_EQ(r.analog_rate_hz, 300.0);
  const double abs_scale = static_cast<double>(static_cast<float>(s.scale));
  for (Eigen::Index f = 0; f < 5; ++f) {
    EXPECT_DOUBLE_EQ(r.trial.times_s[static_cast<size_t>(f)], static_cast<double>(f) / 100.0);
    for (Eigen::Index m = 0; m < 3; ++m) {
      const auto& pt = s.points[static_cast<size_t>(f * 3 + m)];
      const size_t idx = static_cast<size_t>(f * 3 + m);
      if (pt[3] < 0) {
        EXPECT_FALSE(r.trial.is_valid(f, m));
        EXPECT_TRUE(r.trial.position(f, m).array().isNaN().all());
        EXPECT_TRUE(std::isnan(r.residuals_m[idx]));
        continue;
      }
      ASSERT_TRUE(r.trial.is_valid(f, m)) << f << "," << m;
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(r.trial.position(f, m)[k], expected_m(s, pt[static_cast<size_t>(k)])) << f << "," << m << "," << k;
      EXPECT_DOUBLE_EQ(r.residuals_m[idx], 7.0 * abs_scale / 1000.0);
      EXPECT_EQ(r.camera_masks[idx], 5);
    }
  }
  EXPECT_NO_THROW(r.trial.check());
}

INSTANTIATE_TEST_SUITE_P(AllProcessorsAndStorages, c3d_formats,
                         ::testing::Values(Format{84, true}, Format{84, false}, Format{85, true}, Format{85, false},
                                           Format{86, true}, Format{86, false}),
                         [](const auto& info) {
                           const char* p = info.param.processor == 84   ? "Intel"
                                           : info.param.processor == 85 ? "Dec"
                                                                        : "Mips";
                           return std::string(p) + (info.param.float_storage ? "Float" : "Int");
                         });

TEST(c3d_synthetic, DecFloatsFollowTheVaxLayout) {
  SynthC3d s = make_synth(85, true);
  s.rate = 200.0;
  const test::BuiltC3d b = test::build_c3d(s);
  // 200 = 0.78125 × 2^8: exponent 136, fraction bits 1001000 → word 0x4448, stored low byte first.
  const size_t at = b.data.at("POINT:RATE");
  EXPECT_EQ(std::vector<uint8_t>(b.bytes.begin() + static_cast<long>(at), b.bytes.begin() + static_cast<long>(at) + 4),
            (std::vector<uint8_t>{0x48, 0x44, 0x00, 0x00}));
  EXPECT_EQ(parse(b).trial.frame_rate_hz, 200.0);
}

TEST(c3d_synthetic, DecReservedOperandIsAGap) {
  const SynthC3d s = make_synth(85, true);
  test::BuiltC3d b = test::build_c3d(s);
  b.bytes[b.data_start + 1] = 0x80;  // frame 0, marker A, x: sign set, exponent 0
  b.bytes[b.data_start] = 0x00;
  const C3dReadResult r = parse(b);
  EXPECT_FALSE(r.trial.is_valid(0, 0));
  ASSERT_EQ(r.warnings.size(), 1U);
  EXPECT_NE(r.warnings[0].find("non-finite"), std::string::npos);
}

TEST(c3d_synthetic, LabelsContinueInLabels2AndMissingLabelsAreGenerated) {
  SynthC3d s = make_synth(84, true);
  s.labels_per_parameter = 2;
  const C3dReadResult r = parse(test::build_c3d(s));
  EXPECT_EQ(r.trial.marker_names, s.labels);
  EXPECT_NE(r.parameter("POINT", "LABELS2"), nullptr);
}

TEST(c3d_synthetic, FirstFrameOffsetsTimes) {
  SynthC3d s = make_synth(86, false);
  s.first_frame = 10;
  const C3dReadResult r = parse(test::build_c3d(s));
  EXPECT_EQ(r.trial.first_frame, 10);
  EXPECT_DOUBLE_EQ(r.trial.times_s[0], 9.0 / 100.0);
}

class c3d_long_trial : public ::testing::TestWithParam<SynthC3d::Frames> {};

TEST_P(c3d_long_trial, MoreThan65535Frames) {
  SynthC3d s;
  s.float_storage = false;
  s.analog_channels = 0;
  s.labels = {"P"};
  s.frames = 70000;
  s.frames_as = GetParam();
  for (int f = 0; f < s.frames; ++f) s.points.push_back({static_cast<double>(f % 3000), 1.0, 2.0, 0.0});
  const C3dReadResult r = parse(test::build_c3d(s));
  ASSERT_EQ(r.trial.frame_count(), 70000);
  EXPECT_EQ(r.trial.position(69999, 0).x(), expected_m(s, 69999 % 3000));
}

INSTANTIATE_TEST_SUITE_P(FrameCountParameters, c3d_long_trial,
                         ::testing::Values(SynthC3d::Frames::float32, SynthC3d::Frames::saturated_trial,
                                           SynthC3d::Frames::saturated_long),
                         [](const auto& info) {
                           switch (info.param) {
                             case SynthC3d::Frames::float32:
                               return std::string("FramesAsFloat");
                             case SynthC3d::Frames::saturated_trial:
                               return std::string("TrialFields");
                             case SynthC3d::Frames::saturated_long:
                               return std::string("LongFrames");
                             default:
                               return std::string("Int16");
                           }
                         });

TEST(c3d_synthetic, UnitsMetresAndCentimetres) {
  for (const auto& [units, per_metre] : {std::pair<std::string, double>{"m", 1.0}, {"cm", 100.0}}) {
    SynthC3d s = make_synth(84, true);
    s.units = units;
    const C3dReadResult r = parse(test::build_c3d(s));
    EXPECT_EQ(r.point_units, units);
    EXPECT_EQ(r.trial.position(0, 0).x(), static_cast<double>(static_cast<float>(100.5)) / per_metre);
  }
}

}  // namespace
}  // namespace msk::io
