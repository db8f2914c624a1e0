// The motion source's perturbations of a trial: samples removed at random (the same seed
// removes the same samples, about the fraction asked), two markers swapped over a stretch
// of rows (gaps travel with their marker), and bad requests refused with their text.
#include <fusion/source/perturb.hpp>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace {

namespace src = msk::fusion::source;

msk::io::MarkerTrial trial(Eigen::Index frames = 200) {
  msk::io::MarkerTrial t;
  t.resize(frames, 3);
  t.marker_names = {"A", "B", "C"};
  t.source = "test trial";
  for (Eigen::Index f = 0; f < frames; ++f)
    for (Eigen::Index m = 0; m < 3; ++m)
      t.set_position(f, m, Eigen::Vector3d(static_cast<double>(f), static_cast<double>(m), 0));
  return t;
}

long long present(const msk::io::MarkerTrial& t) {
  long long n = 0;
  for (Eigen::Index f = 0; f < t.frame_count(); ++f)
    for (Eigen::Index m = 0; m < t.marker_count(); ++m) n += t.is_valid(f, m) ? 1 : 0;
  return n;
}

TEST(MarkerPerturbation, RemovesAboutTheFractionAndTheSameSamplesForTheSameSeed) {
  auto a = trial(), b = trial(), c = trial();
  const auto notes = src::perturb_markers(a, {.drop_fraction = 0.1, .seed = 7});
  src::perturb_markers(b, {.drop_fraction = 0.1, .seed = 7});
  src::perturb_markers(c, {.drop_fraction = 0.1, .seed = 8});
  const long long removed = 600 - present(a);
  EXPECT_GT(removed, 30);  // 60 expected of 600; a binomial's 4 standard deviations either side
  EXPECT_LT(removed, 90);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0], "removed " + std::to_string(removed) + " of 600 marker samples at random (seed 7)");
  bool same = true, same_as_other_seed = true;
  for (Eigen::Index f = 0; f < 200; ++f)
    for (Eigen::Index m = 0; m < 3; ++m) {
      same = same && a.is_valid(f, m) == b.is_valid(f, m);
      same_as_other_seed = same_as_other_seed && a.is_valid(f, m) == c.is_valid(f, m);
    }
  EXPECT_TRUE(same);
  EXPECT_FALSE(same_as_other_seed);
}

TEST(MarkerPerturbation, SwapsTwoMarkersOverTheRowsAndTheirGapsWithThem) {
  auto t = trial(50);
  t.set_gap(12, 2);
  src::perturb_markers(t, {.swaps = {src::parse_marker_swap("A,C:10:5")}});
  for (Eigen::Index f = 0; f < 50; ++f) {
    const bool swapped = f >= 10 && f < 15;
    if (f == 12) {
      EXPECT_FALSE(t.is_valid(f, 0));  // C's gap is A's now
      EXPECT_DOUBLE_EQ(t.position(f, 2).y(), 0);
      continue;
    }
    EXPECT_DOUBLE_EQ(t.position(f, 0).y(), swapped ? 2 : 0) << "row " << f;
    EXPECT_DOUBLE_EQ(t.position(f, 2).y(), swapped ? 0 : 2) << "row " << f;
    EXPECT_DOUBLE_EQ(t.position(f, 1).y(), 1);
  }
}

TEST(MarkerPerturbation, BadRequestsAreRefusedWithTheirText) {
  auto t = trial(20);
  const auto refused = [&](const src::MarkerPerturbation& p, const std::string& part) {
    try {
      src::perturb_markers(t, p);
      ADD_FAILURE() << "no error for " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  refused({.drop_fraction = 1.5}, "1.5");
  refused({.swaps = {{.a = "A", .b = "Z", .first = 0, .count = 2}}}, "marker Z is not in test trial");
  refused({.swaps = {{.a = "A", .b = "B", .first = 15, .count = 10}}}, "frames outside the trial's 20");
  EXPECT_THROW(src::parse_marker_swap("A,B:10"), std::invalid_argument);
  EXPECT_THROW(src::parse_marker_swap("A:B:1:2"), std::invalid_argument);
  const auto s = src::parse_marker_swap("R.Thigh.Upper,R.Thigh.Front:60:20");
  EXPECT_EQ(s.a, "R.Thigh.Upper");
  EXPECT_EQ(s.b, "R.Thigh.Front");
  EXPECT_EQ(s.first, 60);
  EXPECT_EQ(s.count, 20);
}

}  // namespace
