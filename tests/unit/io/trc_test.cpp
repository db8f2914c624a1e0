// TRC reader and writer on the real gait2392 trials, format variants and round trips.
#include <io/trc.hpp>

#include "motion_test_support.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace msk::io {
namespace {

using test::data_file;

/// Independent decoding of data row `row` (0-based) of a TRC file: the text line split on
/// tabs, each cell converted with strtod; returns frame, time and the coordinates in mm.
std::vector<double> decode_row_by_hand(const std::filesystem::path& p, int row) {
  std::istringstream in(test::slurp(p));
  std::string line;
  for (int i = 0; i < 6 + row + 1; ++i) std::getline(in, line);  // 5 header lines + 1 blank line
  std::vector<double> cells;
  std::istringstream cells_in(line);
  std::string cell;
  while (std::getline(cells_in, cell, '\t'))
    if (!cell.empty()) cells.push_back(std::strtod(cell.c_str(), nullptr));
  return cells;
}

void expect_row_matches(const TrcReadResult& r, const std::filesystem::path& p, int row) {
  const auto cells = decode_row_by_hand(p, row);
  const auto markers = r.trial.marker_count();
  ASSERT_EQ(cells.size(), static_cast<size_t>(2 + 3 * markers));
  EXPECT_EQ(r.trial.first_frame + row, static_cast<int64_t>(cells[0]));
  EXPECT_EQ(r.trial.times_s[static_cast<size_t>(row)], cells[1]);
  for (Eigen::Index m = 0; m < markers; ++m) {
    ASSERT_TRUE(r.trial.is_valid(row, m));
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(r.trial.position(row, m)[k], cells[static_cast<size_t>(2 + 3 * m + k)] / 1000.0)
          << "row " << row << " marker " << m << " coordinate " << k;
  }
}

TEST(trc, Walk1MatchesReadmeAndHandDecoding) {
  const auto p = data_file("gait2392-subject01/subject01_walk1.trc");
  if (p.empty()) GTEST_FAIL() << "MSK_DATA_ROOT not set or dataset missing";
  const TrcReadResult r = read_trc(p);
  EXPECT_EQ(r.trial.marker_count(), 41);
  EXPECT_EQ(r.trial.frame_count(), 151);
  EXPECT_EQ(r.trial.frame_rate_hz, 60.0);
  EXPECT_EQ(r.header.units, "mm");
  EXPECT_EQ(r.header.num_frames, 151);
  EXPECT_EQ(r.header.num_markers, 41);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_EQ(r.trial.marker_names.front(), "R.ASIS");
  EXPECT_EQ(r.trial.marker_names.back(), "Top.Head");
  EXPECT_EQ(r.trial.first_frame, 1);
  // No gaps in walk1.
  for (auto v : r.trial.valid) ASSERT_EQ(v, 1);
  expect_row_matches(r, p, 0);
  expect_row_matches(r, p, 150);
  // Times are rounded to milliseconds in the file: frame 2 is at 0.017 s, not 1/60 s.
  EXPECT_EQ(r.trial.times_s[1], 0.017);
  EXPECT_NO_THROW(r.trial.check());
}

TEST(trc, StaticMatchesReadme) {
  const auto p = data_file("gait2392-subject01/subject01_static.trc");
  if (p.empty()) GTEST_FAIL() << "MSK_DATA_ROOT not set or dataset missing";
  const TrcReadResult r = read_trc(p);
  EXPECT_EQ(r.trial.marker_count(), 49);
  EXPECT_EQ(r.trial.frame_count(), 300);
  EXPECT_EQ(r.trial.frame_rate_hz, 60.0);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_TRUE(r.trial.marker_index("Top.Head").has_value());
  expect_row_matches(r, p, 0);
  expect_row_matches(r, p, 299);
}

void expect_same_trial(const MarkerTrial& a, const MarkerTrial& b, double tol) {
  ASSERT_EQ(a.marker_names, b.marker_names);
  ASSERT_EQ(a.frame_count(), b.frame_count());
  EXPECT_EQ(a.frame_rate_hz, b.frame_rate_hz);
  EXPECT_EQ(a.first_frame, b.first_frame);
  EXPECT_EQ(a.times_s, b.times_s);
  EXPECT_EQ(a.valid, b.valid);
  for (Eigen::Index f = 0; f < a.frame_count(); ++f)
    for (Eigen::Index c = 0; c < a.positions_m.cols(); ++c) {
      const double x = a.positions_m(f, c);
      const double y = b.positions_m(f, c);
      if (std::isnan(x)) {
        ASSERT_TRUE(std::isnan(y)) << f << "," << c;
      } else if (tol == 0.0) {
        ASSERT_EQ(x, y) << f << "," << c;
      } else {
        ASSERT_NEAR(x, y, tol) << f << "," << c;
      }
    }
}

TEST(trc, RoundTripOfRealTrialIsIdentical) {
  const auto p = data_file("gait2392-subject01/subject01_walk1.trc");
  if (p.empty()) GTEST_FAIL() << "MSK_DATA_ROOT not set or dataset missing";
  const TrcReadResult original = read_trc(p);
  const auto dir = test::scratch_dir("trc_roundtrip");
  // Metres with shortest round-trip digits: bit-identical.
  write_trc(dir / "walk1_m.trc", original.trial, TrcWriteOptions{.units = "m"});
  const TrcReadResult in_m = read_trc(dir / "walk1_m.trc");
  EXPECT_TRUE(in_m.warnings.empty());
  expect_same_trial(original.trial, in_m.trial, 0.0);
  // Millimetres: one rounding of the ×1000 / ÷1000 conversion, far below 1e-9 m.
  write_trc(dir / "walk1_mm.trc", original.trial, TrcWriteOptions{.units = "mm"});
  const TrcReadResult in_mm = read_trc(dir / "walk1_mm.trc");
  EXPECT_EQ(in_mm.header.units, "mm");
  expect_same_trial(original.trial, in_mm.trial, 1e-15);
  std::filesystem::remove_all(dir);
}

MarkerTrial synthetic_trial_with_gaps() {
  MarkerTrial t;
  t.resize(4, 3);
  t.marker_names = {"A", "B.two", "C_3"};
  t.frame_rate_hz = 120.0;
  t.first_frame = 10;
  for (Eigen::Index f = 0; f < 4; ++f) {
    t.times_s[static_cast<size_t>(f)] = static_cast<double>(f) / 120.0;
    for (Eigen::Index m = 0; m < 3; ++m)
      t.set_position(f, m, Eigen::Vector3d(0.1 * f + m, -1.0 / 3.0 * m, 1e-7 * (f + 1)));
  }
  t.set_gap(1, 0);
  t.set_gap(3, 2);  // trailing marker: written as trailing empty cells
  return t;
}

TEST(trc, RoundTripKeepsGapsAndFirstFrame) {
  const MarkerTrial t = synthetic_trial_with_gaps();
  for (const std::string gap : {"", "NaN"}) {
    const std::string text = format_trc(t, TrcWriteOptions{.units = "m", .gap_text = gap});
    const TrcReadResult r = parse_trc(text, "synthetic.trc");
    expect_same_trial(t, r.trial, 0.0);
    EXPECT_FALSE(r.trial.is_valid(1, 0));
    EXPECT_TRUE(std::isnan(r.trial.position(1, 0).x()));
    EXPECT_EQ(r.trial.first_frame, 10);
  }
  const TrcReadResult cm = parse_trc(format_trc(t, TrcWriteOptions{.units = "cm"}), "cm.trc");
  expect_same_trial(t, cm.trial, 1e-15);
}

TEST(trc, WriterRejectsWhatItCannotRepresent) {
  MarkerTrial t = synthetic_trial_with_gaps();
  EXPECT_THROW(format_trc(t, TrcWriteOptions{.units = "inch"}), std::invalid_argument);
  EXPECT_THROW(format_trc(t, TrcWriteOptions{.significant_digits = 18}), std::invalid_argument);
  t.marker_names[1] = "bad\tname";
  EXPECT_THROW(format_trc(t), std::invalid_argument);
  t = synthetic_trial_with_gaps();
  t.positions_m(0, 0) = std::nan("");  // NaN while marked valid
  EXPECT_THROW(format_trc(t), std::invalid_argument);
  EXPECT_THROW(write_trc("/nonexistent-dir/x.trc", synthetic_trial_with_gaps()), IoError);
}

}  // namespace
}  // namespace msk::io
