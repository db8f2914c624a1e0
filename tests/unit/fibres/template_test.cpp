// The Blemker–Delp fibre templates: sizes, the unit cube, exact section planes, the shape of
// each kind, even spread, no crossing, and bad input.
#include <fibres/fibre_template.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace {

using namespace msk::fibres;

constexpr TemplateKind all_kinds[] = {TemplateKind::parallel, TemplateKind::pennate, TemplateKind::curved,
                                      TemplateKind::fanned};

/// The smallest distance between two of `points`.
double min_distance(const std::vector<Eigen::Vector2d>& points) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t a = 0; a < points.size(); ++a)
    for (size_t b = a + 1; b < points.size(); ++b) best = std::min(best, (points[a] - points[b]).norm());
  return best;
}

/// The side lengths of the bounding box of `points`.
Eigen::Vector2d extent(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Vector2d lo = points.front(), hi = points.front();
  for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return hi - lo;
}

TEST(FibreTemplate, SizesCubeAndExactPlanes) {
  for (auto kind : all_kinds) {
    SCOPED_TRACE(to_string(kind));
    const auto s = FibreTemplate(kind, 100).slice(15);
    ASSERT_EQ(s.fibres, 100);
    ASSERT_EQ(s.segments, 15);
    ASSERT_EQ(s.points.size(), 100u * 16u);
    for (int k = 0; k < s.fibres; ++k) {
      for (int i = 0; i <= 15; ++i) {
        const auto& p = s.at(k, i);
        EXPECT_EQ(p.z(), static_cast<double>(i) / 15);
        EXPECT_TRUE(p.x() >= 0 && p.x() <= 1 && p.y() >= 0 && p.y() <= 1) << p.transpose();
      }
    }
    EXPECT_EQ(s.fibre(3).size(), 16u);
    EXPECT_EQ(s.section(0).size(), 100u);
  }
}

TEST(FibreTemplate, OneFibreOneSegment) {
  for (auto kind : all_kinds) {
    const auto s = FibreTemplate(kind, 1).slice(1);
    ASSERT_EQ(s.points.size(), 2u);
    EXPECT_EQ(s.at(0, 0).z(), 0.0);
    EXPECT_EQ(s.at(0, 1).z(), 1.0);
  }
}

TEST(FibreTemplate, ParallelIsStraightAndEvenlySpread) {
  for (int n : {10, 16, 50, 100, 101, 256, 1000}) {
    SCOPED_TRACE(n);
    const auto s = FibreTemplate(TemplateKind::parallel, n).slice(15);
    for (int k = 0; k < n; ++k)
      for (int i = 0; i <= 15; ++i) EXPECT_NEAR((s.at(k, i) - s.at(k, 0)).head<2>().norm(), 0.0, 1e-12);
    // The square-grid ideal is 1/√n; balanced rows stay close to it.
    const double ideal = 1.0 / std::sqrt(static_cast<double>(n));
    EXPECT_GE(min_distance(s.section(0)), (n >= 16 ? 0.85 : 0.75) * ideal);
    // Spread over the whole section: the layout spans all but a margin of half a spacing.
    const Eigen::Vector2d e = extent(s.section(0));
    EXPECT_GT(e.minCoeff(), 1 - 2 * ideal);
  }
}

TEST(FibreTemplate, EvenLayoutBalancesRows) {
  const auto layout = even_layout(101);
  ASSERT_EQ(layout.size(), 101u);
  for (const auto& p : layout) EXPECT_TRUE(p.x() > 0 && p.x() < 1 && p.y() > 0 && p.y() < 1);
  EXPECT_NEAR(min_distance(layout), 1.0 / 11, 1e-12);
}

TEST(FibreTemplate, PennateFibresAreStraightAndInclined) {
  const double angle = 25.0, shift = std::tan(angle * std::numbers::pi / 180);
  const auto s = FibreTemplate(TemplateKind::pennate, 100, {.pennation_deg = angle}).slice(10);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d a = s.at(k, 0), b = s.at(k, 10);
    EXPECT_NEAR(b.x() - a.x(), shift, 1e-12);
    EXPECT_NEAR(b.y(), a.y(), 1e-12);
    for (int i = 0; i <= 10; ++i) {  // on the segment from a to b
      const Eigen::Vector3d expected = a + (b - a) * (static_cast<double>(i) / 10);
      EXPECT_NEAR((s.at(k, i) - expected).norm(), 0.0, 1e-12);
    }
  }
}

TEST(FibreTemplate, CurvedFibresBowAndReturn) {
  const auto s = FibreTemplate(TemplateKind::curved, 100, {.curvature = 0.5}).slice(10);
  double largest_bow = 0;
  for (int k = 0; k < 100; ++k) {
    EXPECT_NEAR((s.at(k, 10) - s.at(k, 0)).head<2>().norm(), 0.0, 1e-12);
    const double bow = s.at(k, 5).x() - s.at(k, 0).x();
    EXPECT_GT(bow, 0.0);
    EXPECT_NEAR(s.at(k, 5).y(), s.at(k, 0).y(), 1e-12);
    largest_bow = std::max(largest_bow, bow);
  }
  EXPECT_GT(largest_bow, 0.2);  // the fibres nearest the x = 0 face bow by ~c·w/(1+w)
}

TEST(FibreTemplate, FannedFibresConverge) {
  const double spread = 0.25;
  const auto s = FibreTemplate(TemplateKind::fanned, 100, {.fan_spread = spread}).slice(15);
  const Eigen::Vector2d origin = extent(s.section(0)), insertion = extent(s.section(15));
  EXPECT_NEAR(insertion.x(), spread * origin.x(), 1e-9);
  EXPECT_NEAR(insertion.y(), spread * origin.y(), 1e-9);
  for (int i = 1; i <= 15; ++i)  // the spread shrinks monotonically along the fibres
    EXPECT_LT(extent(s.section(i)).x(), extent(s.section(i - 1)).x());
  for (const auto& p : s.section(15)) EXPECT_NEAR((p - Eigen::Vector2d(0.5, 0.5)).lpNorm<Eigen::Infinity>(), 0, 0.125);
}

TEST(FibreTemplate, KindsDifferFromParallel) {
  const auto parallel = FibreTemplate(TemplateKind::parallel, 64).slice(8);
  for (auto kind : {TemplateKind::pennate, TemplateKind::curved, TemplateKind::fanned}) {
    const auto other = FibreTemplate(kind, 64).slice(8);
    double difference = 0;
    for (size_t j = 0; j < other.points.size(); ++j)
      difference = std::max(difference, (other.points[j] - parallel.points[j]).norm());
    EXPECT_GT(difference, 0.1) << to_string(kind);
  }
}

/// No crossing: on every section no two fibres coincide, fibres of one layout row keep their
/// x order and fibres of different rows keep their y order.
void expect_no_crossing(const FibreTemplate& t, int segments) {
  const auto s = t.slice(segments);
  const auto& uv = t.layout();
  for (int i = 0; i <= segments; ++i) {
    const auto section = s.section(i);
    EXPECT_GT(min_distance(section), 1e-3) << "section " << i;
    for (size_t a = 0; a < section.size(); ++a) {
      for (size_t b = a + 1; b < section.size(); ++b) {
        if (uv[a].y() == uv[b].y())
          EXPECT_EQ(uv[a].x() < uv[b].x(), section[a].x() < section[b].x()) << "section " << i;
        else
          EXPECT_EQ(uv[a].y() < uv[b].y(), section[a].y() < section[b].y()) << "section " << i;
      }
    }
  }
}

TEST(FibreTemplate, FibresDoNotCross) {
  for (auto kind : all_kinds) {
    SCOPED_TRACE(to_string(kind));
    expect_no_crossing(FibreTemplate(kind, 100), 15);
    expect_no_crossing(FibreTemplate(kind, 37, {.curvature = 0.9, .fan_spread = 0.1, .weight_gain = 10}), 20);
  }
}

TEST(FibreTemplate, CurveIntersectsEachPlaneOnce) {
  RationalQuadratic c;
  c.control = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0.2), Eigen::Vector3d(0, 1, 1)};
  c.weight = 5;
  double previous = -1;
  for (int i = 0; i <= 100; ++i) {
    const double z = i / 100.0, t = c.parameter_at_z(z);
    EXPECT_NEAR(c.point(t).z(), z, 1e-13);
    EXPECT_GT(t, previous);
    previous = t;
  }
  EXPECT_THROW(c.parameter_at_z(1.5), std::invalid_argument);
  EXPECT_THROW(c.parameter_at_z(std::nan("")), std::invalid_argument);
  c.weight = 0;
  EXPECT_THROW(c.parameter_at_z(0.5), std::invalid_argument);
}

TEST(FibreTemplate, BadCountsThrow) {
  for (int n : {0, -1, FibreTemplate::max_fibres + 1})
    EXPECT_THROW(FibreTemplate(TemplateKind::parallel, n), std::invalid_argument) << n;
  const FibreTemplate t(TemplateKind::parallel, 10);
  for (int m : {0, -3, FibreTemplate::max_segments + 1}) EXPECT_THROW(t.slice(m), std::invalid_argument) << m;
  EXPECT_THROW(FibreTemplate(TemplateKind::parallel, FibreTemplate::max_fibres).slice(1000), std::invalid_argument);
  EXPECT_THROW(even_layout(0), std::invalid_argument);
  EXPECT_THROW(t.curve(10), std::out_of_range);
  EXPECT_THROW(t.slice(2).at(0, 3), std::out_of_range);
}

TEST(FibreTemplate, BadOptionsThrow) {
  const double nan = std::nan("");
  EXPECT_THROW(FibreTemplate(TemplateKind::pennate, 10, {.pennation_deg = 0}), std::invalid_argument);
  EXPECT_THROW(FibreTemplate(TemplateKind::pennate, 10, {.pennation_deg = 50}), std::invalid_argument);
  EXPECT_THROW(FibreTemplate(TemplateKind::pennate, 10, {.pennation_deg = nan}), std::invalid_argument);
  EXPECT_THROW(FibreTemplate(TemplateKind::curved, 10, {.curvature = 0}), std::invalid_argument);
  EXPECT_THROW(FibreTemplate(TemplateKind::curved, 10, {.curvature = 1}), std::invalid_argument);
  EXPECT_THROW(FibreTemplate(TemplateKind::fanned, 10, {.fan_spread = 0}), std::invalid_argument);
  EXPECT_THROW(FibreTemplate(TemplateKind::fanned, 10, {.fan_spread = 1.5}), std::invalid_argument);
  EXPECT_THROW(FibreTemplate(TemplateKind::parallel, 10, {.weight_gain = -1}), std::invalid_argument);
  EXPECT_THROW(FibreTemplate(TemplateKind::parallel, 10, {.weight_gain = nan}), std::invalid_argument);
  // Options of other kinds are not read.
  EXPECT_NO_THROW(FibreTemplate(TemplateKind::parallel, 10, {.pennation_deg = 80}));
}

TEST(FibreTemplate, KindNames) {
  for (auto kind : all_kinds) EXPECT_EQ(parse_template_kind(to_string(kind)), kind);
  EXPECT_THROW(parse_template_kind("bipennate"), std::invalid_argument);
}

}  // namespace
