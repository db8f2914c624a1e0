// TRC reader: format variants it accepts and the malformed corpus it must reject with a
// ParseError naming the file and line (tests/unit/io/corpus/trc).
#include <io/trc.hpp>

#include "motion_test_support.hpp"

#include <cmath>
#include <ostream>

namespace msk::io {
namespace {

const std::string kHead =
    "PathFileType\t4\t(X/Y/Z)\tv.trc\n"
    "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n";

TEST(trc_variants, CrlfSpacesTrailingTabsAndMetres) {
  const std::string tabs =
      kHead + "100\t100\t2\t2\tm\t100\t5\t2\nFrame#\tTime\tA\t\t\tB\t\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\t\n\n" +
      "5\t0\t1\t2\t3\t4\t5\t6\t\t\n6\t0.01\t1\t2\t3\t4\t5\t6\t\n";
  std::string crlf;
  for (char c : tabs) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  for (const auto& text : {tabs, crlf}) {
    const TrcReadResult r = parse_trc(text, "v.trc");
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
    ASSERT_EQ(r.trial.frame_count(), 2);
    EXPECT_EQ(r.trial.first_frame, 5);
    EXPECT_EQ(r.trial.position(1, 1), Eigen::Vector3d(4, 5, 6));  // metres as written
  }
  // Space-separated variant, consecutive names, no blank line.
  const std::string spaces =
      "PathFileType 4 (X/Y/Z) s.trc\nDataRate CameraRate NumFrames NumMarkers Units\n"
      "50 50 1 2 mm\nFrame# Time A B\n X1 Y1 Z1 X2 Y2 Z2\n1 0 1000 2000 3000 4 5 6\n";
  const TrcReadResult s = parse_trc(spaces, "s.trc");
  EXPECT_EQ(s.trial.marker_names, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(s.trial.position(0, 0), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s.trial.frame_rate_hz, 50.0);
}

TEST(trc_variants, GapsAreInvalidWithNaNPositions) {
  const auto path = test::corpus_file("trc/gaps_ok.trc");
  const TrcReadResult r = read_trc(path);
  ASSERT_EQ(r.trial.frame_count(), 3);
  EXPECT_TRUE(r.trial.is_valid(0, 0));
  EXPECT_FALSE(r.trial.is_valid(0, 1));  // NaN cells
  EXPECT_FALSE(r.trial.is_valid(1, 0));  // blank cells
  EXPECT_TRUE(r.trial.is_valid(1, 1));
  EXPECT_FALSE(r.trial.is_valid(2, 1));  // missing trailing cells
  EXPECT_TRUE(r.trial.position(2, 1).array().isNaN().all());
  EXPECT_NO_THROW(r.trial.check());
}

TEST(trc_variants, WrongHeaderCountsAreWarningsUnlessStrict) {
  const auto path = test::corpus_file("trc/huge_counts.trc");
  const TrcReadResult r = read_trc(path);  // never allocates by the header's counts
  EXPECT_EQ(r.trial.frame_count(), 2);
  EXPECT_EQ(r.trial.marker_count(), 2);
  ASSERT_EQ(r.warnings.size(), 2U);
  EXPECT_NE(r.warnings[0].find("NumMarkers"), std::string::npos);
  EXPECT_NE(r.warnings[1].find("NumFrames in the header is 99999999999999"), std::string::npos);
  EXPECT_NE(r.warnings[1].find(path.string() + ":line 3"), std::string::npos);
  test::expect_parse_error([&] { read_trc(path, TrcReadOptions{.strict_counts = true}); }, path.string(),
                           Position::line, 3);
}

TEST(trc_variants, ImplausibleStartFrameWithoutRowsIsIgnored) {
  // Found by fuzz_trc: no rows, OrigDataStartFrame 1e17; the trial must stay writable.
  const std::string text = kHead + "60\t60\t0\t1\tmm\t60\t99996666999999999\t0\nFrame#\tTime\tA\n";
  const TrcReadResult r = parse_trc(text, "start.trc");
  EXPECT_EQ(r.trial.frame_count(), 0);
  EXPECT_EQ(r.trial.first_frame, 1);
  EXPECT_NO_THROW(format_trc(r.trial));
}

TEST(trc_variants, ShortRowsCannotInflateMemory) {
  std::string text = kHead + "60\t60\t1\t1\tmm\t60\t1\t1\nFrame#\tTime";
  for (int i = 0; i < 20000; ++i) text += "\tm" + std::to_string(i) + "\t\t";
  text += "\n";
  for (int i = 0; i < 20000; ++i) text += std::to_string(i + 1) + "\t0\n";  // 20000 rows × 20000 gaps
  const std::string msg =
      test::expect_parse_error([&] { parse_trc(text, "inflate.trc"); }, "inflate.trc", Position::line);
  EXPECT_NE(msg.find("too short"), std::string::npos) << msg;
}

struct BadCase {
  const char* file;
  uint64_t line;
  const char* reason;  // a fragment of the message
};

std::ostream& operator<<(std::ostream& os, const BadCase& c) { return os << c.file; }

class trc_malformed : public ::testing::TestWithParam<BadCase> {};

TEST_P(trc_malformed, ThrowsParseErrorNamingFileAndLine) {
  const BadCase c = GetParam();
  const auto path = test::corpus_file(std::string("trc/") + c.file);
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  const std::string msg = test::expect_parse_error([&] { read_trc(path); }, path.string(), Position::line, c.line);
  EXPECT_NE(msg.find(c.reason), std::string::npos) << msg;
  // The in-memory variant reports the same position under the caller's name.
  test::expect_parse_error([&] { parse_trc(test::slurp(path), "mem"); }, "mem", Position::line, c.line);
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, trc_malformed,
    ::testing::Values(BadCase{"bad_magic.trc", 1, "PathFileType"}, BadCase{"binary_garbage.trc", 1, "not a TRC file"},
                      BadCase{"truncated_header.trc", 3, "unexpected end of file"},
                      BadCase{"truncated_before_names.trc", 4, "names line"}, BadCase{"bad_rate.trc", 3, "DataRate"},
                      BadCase{"zero_rate.trc", 3, "DataRate"}, BadCase{"nan_rate.trc", 3, "DataRate"},
                      BadCase{"unknown_units.trc", 3, "furlong"}, BadCase{"no_marker_names.trc", 4, "no marker names"},
                      BadCase{"bad_names_line.trc", 4, "Frame#"}, BadCase{"too_many_values.trc", 8, "holds 9 cells"},
                      BadCase{"bad_number.trc", 8, "'2.3.4'"}, BadCase{"infinite_coordinate.trc", 8, "infinite"},
                      BadCase{"nan_time.trc", 8, "time"}, BadCase{"bad_frame_number.trc", 8, "'two'"},
                      BadCase{"truncated_row.trc", 8, "frame number and a time"},
                      BadCase{"truncated_mid_row.trc", 7, "2 of 3 coordinates"},
                      BadCase{"partial_marker.trc", 7, "2 of 3 coordinates"}),
    [](const auto& info) {
      std::string n = info.param.file;
      return n.substr(0, n.find('.'));
    });

TEST(trc_malformed_file, MissingFileIsIoError) { EXPECT_THROW(read_trc("/nonexistent/none.trc"), IoError); }

}  // namespace
}  // namespace msk::io
