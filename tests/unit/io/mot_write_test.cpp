// MOT writer: layout, round trips through read_mot (radians and degrees), the LHDL hip
// flexion sweep read → written → read, and rejected trials.
#include <io/mot.hpp>

#include "motion_test_support.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace msk::io {
namespace {

CoordinateTrial small_trial() {
  CoordinateTrial t;
  t.name = "walk";
  t.names = {"pelvis_tx", "hip_flexion_r", "knee_angle_r"};
  t.times_s = {0.0, 1.0 / 60.0, 2.0 / 60.0};
  t.values.resize(3, 3);
  t.values << 0.1, 0.3, -1.0 / 3.0,       //
      0.2, std::numbers::pi / 7, -1e-17,  //
      -0.3, 1.23456789012345678, 2.0;
  t.translational = {1, 0, 0};
  t.header["DataType"] = "double";
  return t;
}

void expect_same_values(const CoordinateTrial& a, const CoordinateTrial& b) {
  ASSERT_EQ(a.names, b.names);
  ASSERT_EQ(a.times_s, b.times_s);
  ASSERT_EQ(a.values.rows(), b.values.rows());
  ASSERT_EQ(a.values.cols(), b.values.cols());
  for (Eigen::Index r = 0; r < a.values.rows(); ++r)
    for (Eigen::Index c = 0; c < a.values.cols(); ++c) EXPECT_EQ(a.values(r, c), b.values(r, c)) << r << "," << c;
}

TEST(mot_write, LayoutIsOpenSim4) {
  const std::string text = format_mot(small_trial());
  const std::string head =
      "walk\nversion=1\nnRows=3\nnColumns=4\ninDegrees=no\nDataType=double\nendheader\n"
      "time\tpelvis_tx\thip_flexion_r\tknee_angle_r\n0\t0.1\t0.3\t";
  EXPECT_EQ(text.substr(0, head.size()), head) << text;
  EXPECT_EQ(text.back(), '\n');
}

// OpenSim's analyses describe their results in free text between the keys and endheader;
// the reader keeps the keys and skips the text.
TEST(mot_write, DescriptionLinesSitBeforeEndheaderAndReadBack) {
  const std::vector<std::string> text{"", "Units are S.I. units (second, meters, Newtons, ...)", ""};
  const std::string out = format_mot(small_trial(), {.keep_header = false, .description = text});
  const std::string head =
      "walk\nversion=1\nnRows=3\nnColumns=4\ninDegrees=no\n\nUnits are S.I. units (second, meters, Newtons, "
      "...)\n\nendheader\ntime\t";
  EXPECT_EQ(out.substr(0, head.size()), head) << out;
  const CoordinateTrial back = parse_mot(out, "described.sto");
  EXPECT_TRUE(back.warnings.empty()) << back.warnings[0];
  expect_same_values(small_trial(), back);
  for (const std::string bad : {"a=b", "two\nlines", "endheader"})
    EXPECT_THROW(format_mot(small_trial(), {.description = {bad}}), std::invalid_argument) << bad;
}

TEST(mot_write, RadiansRoundTripBitIdentical) {
  const CoordinateTrial t = small_trial();
  const CoordinateTrial back = parse_mot(format_mot(t), "back.mot");
  EXPECT_TRUE(back.warnings.empty()) << back.warnings[0];
  EXPECT_EQ(back.name, "walk");
  EXPECT_FALSE(back.in_degrees_source);
  EXPECT_EQ(back.translational, t.translational);
  EXPECT_EQ(back.header.at("DataType"), "double");
  expect_same_values(t, back);
}

TEST(mot_write, DegreesConvertRotationsOnly) {
  const CoordinateTrial t = small_trial();
  const std::string text = format_mot(t, {.in_degrees = true});
  EXPECT_NE(text.find("inDegrees=yes\n"), std::string::npos);
  const CoordinateTrial raw = parse_mot(text, "deg.mot", {.convert_to_radians = false});
  for (Eigen::Index r = 0; r < 3; ++r) {
    EXPECT_EQ(raw.values(r, 0), t.values(r, 0));  // pelvis_tx: metres, untouched
    EXPECT_DOUBLE_EQ(raw.values(r, 1), t.values(r, 1) * 180.0 / std::numbers::pi);
  }
  const CoordinateTrial back = parse_mot(text, "deg.mot");
  for (Eigen::Index r = 0; r < 3; ++r)
    for (Eigen::Index c = 0; c < 3; ++c) EXPECT_NEAR(back.values(r, c), t.values(r, c), 1e-15);
}

TEST(mot_write, WriteFileAndReadBack) {
  const auto dir = test::scratch_dir("mot_write");
  const auto path = dir / "trial.mot";
  const CoordinateTrial t = small_trial();
  write_mot(path, t, {.name = "renamed"});
  const CoordinateTrial back = read_mot(path);
  EXPECT_EQ(back.name, "renamed");
  expect_same_values(t, back);
  std::filesystem::remove_all(dir);
  EXPECT_THROW(write_mot(dir / "missing" / "x.mot", t), IoError);
}

TEST(mot_write, NonFiniteValuesReadBackWhenAllowed) {
  CoordinateTrial t = small_trial();
  t.values(1, 2) = std::numeric_limits<double>::quiet_NaN();
  const std::string text = format_mot(t);
  EXPECT_THROW(parse_mot(text, "nan.mot"), ParseError);
  const CoordinateTrial back = parse_mot(text, "nan.mot", {.allow_non_finite_values = true});
  EXPECT_TRUE(std::isnan(back.values(1, 2)));
}

TEST(mot_write, SignificantDigits) {
  const std::string text = format_mot(small_trial(), {.significant_digits = 4});
  EXPECT_NE(text.find("\t1.235\t"), std::string::npos) << text;
  EXPECT_THROW(format_mot(small_trial(), {.significant_digits = 18}), std::invalid_argument);
}

TEST(mot_write, RejectsInconsistentTrials) {
  auto bad = [](auto edit) {
    CoordinateTrial t = small_trial();
    edit(t);
    EXPECT_THROW(format_mot(t), std::invalid_argument);
  };
  bad([](CoordinateTrial& t) { t.times_s.pop_back(); });
  bad([](CoordinateTrial& t) { t.names.pop_back(); });
  bad([](CoordinateTrial& t) { t.translational.pop_back(); });
  bad([](CoordinateTrial& t) { t.names[0] = "pelvis tx"; });
  bad([](CoordinateTrial& t) { t.names[0] = ""; });
  bad([](CoordinateTrial& t) { t.names[0] = "Time"; });
  bad([](CoordinateTrial& t) { t.times_s[1] = std::numeric_limits<double>::infinity(); });
  bad([](CoordinateTrial& t) { t.name = "a=b"; });
  bad([](CoordinateTrial& t) { t.name = "endheader"; });
  bad([](CoordinateTrial& t) { t.header["note"] = "two\nlines"; });
}

TEST(mot_write, LhdlFlexionSweepReadWriteReadIsIdentical) {
  const auto p = test::data_file("lhdl-hip/kinematics/hip_flexion.mot");
  if (p.empty()) GTEST_FAIL() << "MSK_DATA_ROOT not set or dataset missing";
  // In radians (converted on reading): written in radians, read back bit-identical.
  const CoordinateTrial t = read_mot(p);
  ASSERT_EQ(t.row_count(), 36);
  const CoordinateTrial back = parse_mot(format_mot(t), "flexion_rad.mot");
  expect_same_values(t, back);
  EXPECT_EQ(back.name, "hip_flexion");
  // The nRows=51 of the source file is corrected: no warning on the written file.
  EXPECT_TRUE(back.warnings.empty()) << back.warnings[0];
  // In degrees as stored: written in degrees, read back unconverted, bit-identical too, and
  // converted on reading, the same radians as reading the original.
  const CoordinateTrial deg = read_mot(p, {.convert_to_radians = false});
  const std::string text = format_mot(deg, {.in_degrees = true});
  expect_same_values(deg, parse_mot(text, "flexion_deg.mot", {.convert_to_radians = false}));
  expect_same_values(t, parse_mot(text, "flexion_deg.mot"));
}

}  // namespace
}  // namespace msk::io
