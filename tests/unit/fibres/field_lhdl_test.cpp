// The harmonic field and its isolines on the LHDL hip muscles (atlas/lhdl_hip.textproto): the
// attachment areas map to disjoint vertex sets, the field obeys the discrete maximum principle,
// and the 16 levels of a 15-segment fibre give contours. Prints the timings and loop counts.
#include <atlas/manifest.hpp>
#include <fibres/attachment.hpp>
#include <fibres/harmonic_field.hpp>
#include <fibres/isolines.hpp>

#include <gtest/gtest.h>

#include "fibres/cylinder_phantom.hpp"
#include "support/data_root.hpp"
#include "support/lhdl_model.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

namespace {

using namespace msk;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

TEST(HarmonicFieldLhdl, FieldAndContoursOfTheHipMuscles) {
  if (!fs::exists(test_data::data_root() / "lhdl-hip")) GTEST_SKIP() << "no LHDL data under " << test_data::data_root();
  for (const char* name : {"gluteus_maximus_r", "gluteus_medius_r", "iliacus_r", "psoas_r"}) {
    SCOPED_TRACE(name);
    const auto* muscle = test_data::lhdl_model().find_muscle(name);
    ASSERT_NE(muscle, nullptr);
    const auto& mesh = test_data::lhdl_model().find_mesh(muscle->mesh_part)->mesh;
    auto t0 = Clock::now();
    const auto origin = fibres::attachment_vertices(mesh, muscle->origin_area);
    const auto insertion = fibres::attachment_vertices(mesh, muscle->insertion_area);
    const double attach_ms = ms_since(t0);
    ASSERT_NO_THROW(fibres::check_attachments_disjoint(origin, insertion));
    // The best of three (the machine may be busy): factorisation, then one solve.
    double factor_ms = 1e9, solve_ms = 1e9;
    for (int run = 0; run < 3; ++run) {
      t0 = Clock::now();
      const fibres::HarmonicFieldSolver s(mesh, origin, insertion);
      factor_ms = std::min(factor_ms, ms_since(t0));
      t0 = Clock::now();
      (void)s.solve();
      solve_ms = std::min(solve_ms, ms_since(t0));
    }
    const fibres::HarmonicFieldSolver solver(mesh, origin, insertion);
    const Eigen::VectorXd u = solver.solve();
    EXPECT_GE(u.minCoeff(), 0.0);
    EXPECT_LE(u.maxCoeff(), 1.0);
    std::vector<Eigen::Index> fixed = origin;
    fixed.insert(fixed.end(), insertion.begin(), insertion.end());
    std::sort(fixed.begin(), fixed.end());
    EXPECT_LE(test_data::max_principle_violation(mesh, u, fixed), 1e-12);

    t0 = Clock::now();
    std::string counts;
    size_t total = 0;
    for (const double level : fibres::isoline_levels(15)) {
      const auto loops = fibres::isolines(mesh, u, level);
      EXPECT_GE(loops.size(), 1u) << "level " << level;
      for (const auto& loop : loops) EXPECT_GT(loop.length_m, 0);
      counts += std::to_string(loops.size()) + " ";
      total += loops.size();
    }
    const double contour_ms = ms_since(t0);
    std::printf(
        "%-18s %5ld vertices %5ld triangles, attachment %4zu + %4zu vertices (%.2f ms), %4ld clamped "
        "edges; field: factorise %.2f ms + solve %.2f ms; 16 levels: %zu loops [%s] (%.2f ms)\n",
        name, long(mesh.vertex_count()), long(mesh.triangle_count()), origin.size(), insertion.size(), attach_ms,
        long(solver.clamped_edge_count()), factor_ms, solve_ms, total, counts.c_str(), contour_ms);
  }
}

}  // namespace
