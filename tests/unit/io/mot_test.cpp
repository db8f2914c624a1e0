// MOT/STO reader on the LHDL hip sweeps, header variants and the malformed corpus
// (tests/unit/io/corpus/mot).
#include <io/mot.hpp>

#include "motion_test_support.hpp"

#include <cmath>
#include <numbers>
#include <ostream>

namespace msk::io {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Sweep {
  const char* file;
  const char* coordinate;
  int first_deg;
  int last_deg;
  int rows;
  bool header_rows_wrong;
};

std::ostream& operator<<(std::ostream& os, const Sweep& c) { return os << c.file; }

class mot_lhdl_sweep : public ::testing::TestWithParam<Sweep> {};

TEST_P(mot_lhdl_sweep, RowsRadiansAndWarnings) {
  const Sweep s = GetParam();
  const auto p = test::data_file(std::string("lhdl-hip/kinematics/") + s.file);
  if (p.empty()) GTEST_FAIL() << "MSK_DATA_ROOT not set or dataset missing";
  const CoordinateTrial t = read_mot(p);
  // 2° steps from first to last.
  ASSERT_EQ(s.rows, (s.last_deg - s.first_deg) / 2 + 1);
  ASSERT_EQ(t.row_count(), s.rows);
  ASSERT_EQ(t.column_count(), 9);
  EXPECT_TRUE(t.in_degrees_source);
  EXPECT_TRUE(t.converted_to_radians);
  const auto col = t.column_index(s.coordinate);
  ASSERT_TRUE(col.has_value());
  for (Eigen::Index r = 0; r < t.row_count(); ++r) {
    EXPECT_NEAR(t.times_s[static_cast<size_t>(r)], 0.01 * static_cast<double>(r), 1e-12);
    EXPECT_DOUBLE_EQ(t.values(r, *col), (s.first_deg + 2.0 * static_cast<double>(r)) * kDeg);
    for (Eigen::Index c = 0; c < t.column_count(); ++c)
      if (c != *col) {
        EXPECT_EQ(t.values(r, c), 0.0);
      }
  }
  // xTranslation.. are translations by the naming rule; the three hip angles are rotations.
  for (const char* n : {"xTranslation", "yTranslation", "zTranslation"})
    EXPECT_EQ(t.translational[static_cast<size_t>(*t.column_index(n))], 1) << n;
  for (const char* n : {"xRotation", "hip_flexion_r", "hip_adduction_r", "hip_rotation_r"})
    EXPECT_EQ(t.translational[static_cast<size_t>(*t.column_index(n))], 0) << n;
  // The header's nRows is wrong only for flexion: a warning, not an error.
  const bool warned = !t.warnings.empty() && t.warnings[0].find("rows") != std::string::npos;
  EXPECT_EQ(warned, s.header_rows_wrong) << (t.warnings.empty() ? "" : t.warnings[0]);
  if (s.header_rows_wrong) {
    EXPECT_NE(t.warnings[0].find(p.string() + ":line 3"), std::string::npos) << t.warnings[0];
    EXPECT_NE(t.warnings[0].find("51"), std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(Lhdl, mot_lhdl_sweep,
                         ::testing::Values(Sweep{"hip_flexion.mot", "hip_flexion_r", -10, 60, 36, true},
                                           Sweep{"hip_adduction.mot", "hip_adduction_r", -40, 40, 41, false},
                                           Sweep{"hip_rotation.mot", "hip_rotation_r", -30, 30, 31, false}),
                         [](const auto& info) { return std::string(info.param.coordinate); });

TEST(mot, RotationSweepIsNamedAfterAdduction) {
  // One of the "inaccurate headers": hip_rotation.mot's name line says hip_adduction.
  const auto p = test::data_file("lhdl-hip/kinematics/hip_rotation.mot");
  if (p.empty()) GTEST_FAIL() << "MSK_DATA_ROOT not set or dataset missing";
  EXPECT_EQ(read_mot(p).name, "hip_adduction");
}

TEST(mot, VariantsSpacesCrlfRadiansAndOldHeader) {
  const std::string sto =
      "Coordinates\r\nversion=1\r\nnRows=2\r\nnColumns=4\r\ninDegrees=no\r\nendheader\r\n"
      "time  knee_angle_r  pelvis_tx  lumbar\t\r\n0.0  0.5  1.5  2\r\n\r\n0.1 -0.5 -1.5 3\t\t\r\n";
  const CoordinateTrial a = parse_mot(sto, "a.sto");
  EXPECT_TRUE(a.warnings.empty()) << a.warnings.front();
  ASSERT_EQ(a.row_count(), 2);
  EXPECT_FALSE(a.converted_to_radians);
  EXPECT_EQ(a.values(1, 0), -0.5);
  EXPECT_EQ(a.translational, (std::vector<uint8_t>{0, 1, 0}));
  EXPECT_EQ(a.name, "Coordinates");
  EXPECT_EQ(a.header.at("nColumns"), "4");
  // SIMM-era header; degrees; a listed translational column is not converted.
  const std::string old = "old\ndatacolumns 3\ndatarows 1\ninDegrees=yes\nendheader\ntime\tr\tslide\n0\t90\t0.25\n";
  const CoordinateTrial b = parse_mot(old, "b.mot", MotReadOptions{.translational_columns = {"slide"}});
  EXPECT_TRUE(b.warnings.empty()) << b.warnings.front();
  EXPECT_DOUBLE_EQ(b.values(0, 0), std::numbers::pi / 2);
  EXPECT_EQ(b.values(0, 1), 0.25);
  // Conversion can be switched off.
  EXPECT_EQ(parse_mot(old, "c.mot", MotReadOptions{.convert_to_radians = false}).values(0, 0), 90.0);
  EXPECT_TRUE(is_translational_coordinate_name("PELVIS_TZ"));
  EXPECT_FALSE(is_translational_coordinate_name("hip_rotation_r"));
}

TEST(mot, DegreesWithoutRowsIsAnEmptyTrial) {
  // Found by fuzz_mot: converting the columns of an empty matrix must not touch its (null) data.
  const CoordinateTrial t = parse_mot("inDegrees=yes\nendheader\ntime\ta\tb\n", "empty.mot");
  EXPECT_EQ(t.row_count(), 0);
  EXPECT_EQ(t.column_count(), 2);
}

TEST(mot, HugeHeaderCountsAreWarnings) {
  const auto p = test::corpus_file("mot/huge_counts_ok.mot");
  const CoordinateTrial t = read_mot(p);
  EXPECT_EQ(t.row_count(), 1);
  EXPECT_EQ(t.warnings.size(), 2U);
}

TEST(mot, NonFiniteValuesCanBeAllowed) {
  const auto p = test::corpus_file("mot/nan_value.mot");
  const CoordinateTrial t = read_mot(p, MotReadOptions{.allow_non_finite_values = true});
  EXPECT_TRUE(std::isnan(t.values(1, 0)));
}

struct BadMot {
  const char* file;
  uint64_t line;
  const char* reason;
};

std::ostream& operator<<(std::ostream& os, const BadMot& c) { return os << c.file; }

class mot_malformed : public ::testing::TestWithParam<BadMot> {};

TEST_P(mot_malformed, ThrowsParseErrorNamingFileAndLine) {
  const BadMot c = GetParam();
  const auto path = test::corpus_file(std::string("mot/") + c.file);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const std::string msg = test::expect_parse_error([&] { read_mot(path); }, path.string(), Position::line, c.line);
  EXPECT_NE(msg.find(c.reason), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, mot_malformed,
    ::testing::Values(BadMot{"no_endheader.mot", 7, "endheader"}, BadMot{"binary_garbage.mot", 2, "endheader"},
                      BadMot{"bad_indegrees.mot", 2, "'maybe'"}, BadMot{"no_columns.mot", 9, "no column names"},
                      BadMot{"short_row.mot", 9, "holds 2 values, expected 3"},
                      BadMot{"long_row.mot", 9, "holds 4 values"}, BadMot{"truncated.mot", 9, "holds 2 values"},
                      BadMot{"bad_number.mot", 9, "'1e'"}, BadMot{"nan_value.mot", 9, "not finite"},
                      BadMot{"infinite_time.mot", 9, "not finite"}, BadMot{"empty_cell.mot", 9, "empty value"},
                      BadMot{"empty_column_name.mot", 7, "empty column name"}),
    [](const auto& info) {
      std::string n = info.param.file;
      return n.substr(0, n.find('.'));
    });

TEST(mot_malformed_file, MissingFileIsIoError) { EXPECT_THROW(read_mot("/nonexistent/none.mot"), IoError); }

}  // namespace
}  // namespace msk::io
