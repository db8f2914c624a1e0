// The gradient-domain muscle deformation: identity, the phantom's hip flexion, the LHDL hip's
// four muscles over hip_flexion.mot with and without bone impenetrability, and bad input.
// Current lines are the straight polylines through the moved path points.
#include <atlas/manifest.hpp>
#include <geometry/aabb_tree.hpp>
#include <geometry/validation.hpp>
#include <io/mot.hpp>
#include <model/kinematics.hpp>
#include <model/phantom.hpp>
#include <wrapping/deformation.hpp>
#include <wrapping/neighbours.hpp>

#include <gtest/gtest.h>

#include "support/data_root.hpp"
#include "support/expect_invalid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <string>

namespace {

using namespace msk;
namespace fs = std::filesystem;
using Lines = std::vector<std::vector<Eigen::Vector3d>>;
constexpr double kDeg = std::numbers::pi / 180;

using msk::test_data::data_root;

size_t region_index(const model::PatientModel& m, const std::string& name) {
  for (size_t i = 0; i < m.regions.size(); ++i)
    if (m.regions[i].name == name) return i;
  throw std::invalid_argument("no region " + name);
}

/// The straight polylines through the muscle's path points moved by `motions` (conditional
/// points only when their coordinate is in range).
Lines current_lines(const model::PatientModel& m, const model::Muscle& muscle, const std::vector<model::Pose>& motions,
                    const std::map<std::string, double>& q) {
  Lines out;
  for (const auto& line : muscle.lines) {
    std::vector<Eigen::Vector3d> pts;
    for (const auto& p : line.points) {
      if (!p.coordinate.empty()) {
        double v = 0;
        if (const auto it = q.find(p.coordinate); it != q.end()) {
          v = it->second;
        } else {
          for (const auto& j : m.joints)
            for (const auto& c : j.coordinates)
              if (c.name == p.coordinate) v = c.rest_value;
        }
        if (v < p.range_min || v > p.range_max) continue;
      }
      pts.push_back(motions[region_index(m, p.region)] * p.position);
    }
    out.push_back(std::move(pts));
  }
  return out;
}

/// 100 (V − V_rest) / V_rest of the frame's vertices, summed here over the rest mesh's
/// triangles: the deformer's own volume_error_percent checked from what it returns.
double measured_volume_error_percent(const wrapping::DeformationFrame& f, const geometry::TriangleMesh& rest) {
  geometry::TriangleMesh now = rest;
  now.vertices = f.vertices;
  const double v_rest = geometry::enclosed_volume(rest);
  return 100 * (geometry::enclosed_volume(now) - v_rest) / v_rest;
}

/// Worst figures of a sweep.
struct Worst {
  double volume_percent = 0, drift_m = 0, ms = 0;
  int inverted = 0, frames = 0;
  double penetrating_fraction = 0;
  void add(const wrapping::DeformationFrame& f, Eigen::Index vertices) {
    volume_percent = std::max(volume_percent, std::abs(f.volume_error_percent));
    drift_m = std::max(drift_m, f.attachment_drift_m);
    inverted = std::max(inverted, f.inverted_triangles);
    ms += 1e3 * f.solve_time_s;
    ++frames;
    if (f.penetrating_vertices >= 0)
      penetrating_fraction = std::max(penetrating_fraction, double(f.penetrating_vertices) / double(vertices));
  }
};

TEST(MuscleDeformation, ResamplesByArcLength) {
  const auto r = wrapping::resample_polyline({{0, 0, 0}, {1, 0, 0}, {1, 2, 0}}, 4);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_LT((r[1] - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  EXPECT_LT((r[2] - Eigen::Vector3d(1, 1, 0)).norm(), 1e-15);
  EXPECT_EQ(r[3], Eigen::Vector3d(1, 2, 0));
}

TEST(MuscleDeformation, PhantomIdentityAndHipFlexion) {
  const auto model = model::make_phantom_model();
  const auto rest_motions = model::region_motions(model, {});
  const geometry::AabbTree pelvis(model.find_mesh("pelvis")->mesh), femur(model.find_mesh("femur_r")->mesh);
  for (const auto& muscle : model.muscles) {
    const auto& mesh = model.find_mesh(muscle.mesh_part)->mesh;
    const auto rest_lines = current_lines(model, muscle, rest_motions, {});
    const wrapping::MuscleDeformer deformer(mesh, rest_lines, muscle.origin_area, muscle.insertion_area);
    const auto id = deformer.deform(rest_lines, {}, {});
    EXPECT_LE((id.vertices - mesh.vertices).cwiseAbs().maxCoeff(), 1e-9) << muscle.name;
    EXPECT_EQ(id.inverted_triangles, 0) << muscle.name;
    const size_t o = region_index(model, muscle.origin_region), in = region_index(model, muscle.insertion_region);
    Worst w;
    int pen_off = 0, pen_on = 0;
    for (double deg = 0; deg <= 60 + 1e-9; deg += 5) {
      const std::map<std::string, double> q{{"hip_flexion_r", deg * kDeg}};
      const auto motions = model::region_motions(model, q);
      // Without clearances: every vertex tested (the push-out run below uses them).
      const wrapping::BoneObstacle bones[] = {{&pelvis, motions[region_index(model, "pelvis")]},
                                              {&femur, motions[region_index(model, "femur_r")]}};
      const auto f = deformer.deform(current_lines(model, muscle, motions, q), motions[o], motions[in], bones);
      w.add(f, mesh.vertex_count());
      pen_off = std::max(pen_off, f.penetrating_vertices);
      EXPECT_LE(std::abs(f.volume_error_percent), 0.05) << muscle.name << " at " << deg << " deg";
      EXPECT_NEAR(measured_volume_error_percent(f, mesh), f.volume_error_percent, 1e-6) << muscle.name;
      EXPECT_LE(f.attachment_drift_m, 1e-4) << muscle.name << " at " << deg << " deg";
      EXPECT_EQ(f.inverted_triangles, 0) << muscle.name << " at " << deg << " deg";
    }
    wrapping::DeformationOptions on;
    on.bone_impenetrability = true;
    const wrapping::MuscleDeformer pushing(mesh, rest_lines, muscle.origin_area, muscle.insertion_area, on);
    const auto clear_pelvis = pushing.clearance(pelvis), clear_femur = pushing.clearance(femur);
    for (double deg = 0; deg <= 60 + 1e-9; deg += 5) {
      const std::map<std::string, double> q{{"hip_flexion_r", deg * kDeg}};
      const auto motions = model::region_motions(model, q);
      const wrapping::BoneObstacle bones[] = {{&pelvis, motions[region_index(model, "pelvis")], clear_pelvis},
                                              {&femur, motions[region_index(model, "femur_r")], clear_femur}};
      const auto f = pushing.deform(current_lines(model, muscle, motions, q), motions[o], motions[in], bones);
      pen_on = std::max(pen_on, f.penetrating_vertices);
      EXPECT_LE(std::abs(f.volume_error_percent), 0.05) << muscle.name << " at " << deg << " deg (push-out)";
      EXPECT_NEAR(measured_volume_error_percent(f, mesh), f.volume_error_percent, 1e-6) << muscle.name;
    }
    std::printf("phantom %-12s %5ld vertices: max |volume error| %.2e %%, max drift %.2e mm, inverted %d, "
                "identity error %.1e m, %.2f ms/frame, max penetrating off %d / on %d\n",
                muscle.name.c_str(), long(mesh.vertex_count()), w.volume_percent, 1e3 * w.drift_m, w.inverted,
                (id.vertices - mesh.vertices).cwiseAbs().maxCoeff(), w.ms / w.frames, pen_off, pen_on);
  }
}

const model::PatientModel& lhdl() {
  static const model::PatientModel m =
      atlas::resolve_manifest(fs::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_hip.textproto", {.data_root = data_root()});
  return m;
}

TEST(MuscleDeformation, LhdlHipFlexionSweep) {
  const auto& model = lhdl();
  const auto trial = io::read_mot(data_root() / "lhdl-hip" / "kinematics" / "hip_flexion.mot");
  ASSERT_TRUE(trial.column_index("hip_flexion_r").has_value());
  ASSERT_GT(trial.row_count(), 0);
  const auto rest_motions = model::region_motions(model, {});
  const geometry::AabbTree pelvis(model.find_mesh("pelvis")->mesh), femur(model.find_mesh("femur_r")->mesh);
  for (const char* name : {"gluteus_maximus_r", "gluteus_medius_r", "iliacus_r", "psoas_r"}) {
    const auto* muscle = model.find_muscle(name);
    ASSERT_NE(muscle, nullptr) << name;
    const auto& mesh = model.find_mesh(muscle->mesh_part)->mesh;
    const auto rest_lines = current_lines(model, *muscle, rest_motions, {});
    wrapping::DeformationOptions on;
    on.bone_impenetrability = true;
    const wrapping::MuscleDeformer off_deformer(mesh, rest_lines, muscle->origin_area, muscle->insertion_area);
    const wrapping::MuscleDeformer on_deformer(mesh, rest_lines, muscle->origin_area, muscle->insertion_area, on);
    const auto clear_pelvis = off_deformer.clearance(pelvis), clear_femur = off_deformer.clearance(femur);
    const auto id = off_deformer.deform(rest_lines, {}, {});
    EXPECT_LE((id.vertices - mesh.vertices).cwiseAbs().maxCoeff(), 1e-9) << name;
    const size_t o = region_index(model, muscle->origin_region), in = region_index(model, muscle->insertion_region);
    Worst off, with;
    int pen_off = 0, pen_on = 0, attached = 0;
    for (const int a : off_deformer.attachment()) attached += a >= 0;
    for (Eigen::Index r = 0; r < trial.row_count(); ++r) {
      std::map<std::string, double> q;
      for (size_t c = 0; c < trial.names.size(); ++c)
        if (!trial.translational[c]) q[trial.names[c]] = trial.values(r, static_cast<Eigen::Index>(c));
      const auto motions = model::region_motions(model, q);
      const wrapping::BoneObstacle bones[] = {{&pelvis, motions[region_index(model, "pelvis")], clear_pelvis},
                                              {&femur, motions[region_index(model, "femur_r")], clear_femur}};
      const auto lines = current_lines(model, *muscle, motions, q);
      const double deg = q.at("hip_flexion_r") / kDeg;
      const auto f = off_deformer.deform(lines, motions[o], motions[in], bones);
      const auto g = on_deformer.deform(lines, motions[o], motions[in], bones);
      off.add(f, mesh.vertex_count());
      with.add(g, mesh.vertex_count());
      pen_off = std::max(pen_off, f.penetrating_vertices);
      pen_on = std::max(pen_on, g.penetrating_vertices);
      for (const auto* x : {&f, &g}) {
        const char* mode = x == &f ? "off" : "on";
        EXPECT_LE(std::abs(x->volume_error_percent), 0.05) << name << " at " << deg << " deg, impenetrability " << mode;
        EXPECT_NEAR(measured_volume_error_percent(*x, mesh), x->volume_error_percent, 1e-6)
            << name << " at " << deg << " deg, impenetrability " << mode;
        EXPECT_LE(x->attachment_drift_m, 1e-4) << name << " at " << deg << " deg, impenetrability " << mode;
        // Inverted triangles are not asserted on LHDL (issue 6 states it): after untangling,
        // one triangle next to an attached vertex stays turned just past 90° (91-93°) in a
        // few frames of gluteus maximus and medius without push-out; with it up to ~5, where
        // vertices deep inside the bone (the atlas overlaps it at rest) are pulled to their
        // nearest bone points. The counts are printed below; the phantom test asserts none.
      }
      EXPECT_LE(double(g.penetrating_vertices), 0.005 * double(mesh.vertex_count()))
          << name << " at " << deg << " deg: " << g.penetrating_vertices << " penetrating with impenetrability ("
          << f.penetrating_vertices << " without)";
    }
    std::printf("LHDL %-18s %5ld vertices (%d attached), %d frames: max |volume error| off %.2e / on %.2e %%, "
                "max drift off %.2e / on %.2e mm, max inverted off %d / on %d, max penetrating off %d (%.2f %%) / "
                "on %d (%.2f %%), ms/frame off %.1f / on %.1f\n",
                name, long(mesh.vertex_count()), attached, off.frames, off.volume_percent, with.volume_percent,
                1e3 * off.drift_m, 1e3 * with.drift_m, off.inverted, with.inverted, pen_off,
                100 * off.penetrating_fraction, pen_on, 100 * with.penetrating_fraction, off.ms / off.frames,
                with.ms / with.frames);
  }
}

// Muscle–muscle impenetrability: at the sweep's deepest flexion the psoas, deformed on its own,
// enters the iliacus's deformed surface; with that surface as an obstacle it stays out.
TEST(MuscleDeformation, LhdlNeighbouringMusclesKeepOutOfEachOther) {
  const auto& model = lhdl();
  const auto pairs = wrapping::neighbouring_muscles(model);
  const auto index = [&](const char* name) {
    for (size_t i = 0; i < model.muscles.size(); ++i)
      if (model.muscles[i].name == name) return i;
    throw std::invalid_argument(name);
  };
  const std::pair<size_t, size_t> iliopsoas = std::minmax(index("iliacus_r"), index("psoas_r"));
  EXPECT_NE(std::find(pairs.begin(), pairs.end(), iliopsoas), pairs.end()) << "iliacus and psoas are neighbours";
  for (const auto& [a, b] : pairs) std::printf("neighbours: %s - %s\n", model.muscles[a].name.c_str(), model.muscles[b].name.c_str());

  const std::map<std::string, double> q{{"hip_flexion_r", 60 * kDeg}};
  const auto rest_motions = model::region_motions(model, {}), motions = model::region_motions(model, q);
  const auto deformed = [&](const model::Muscle& muscle, const wrapping::DeformationOptions& options,
                            std::span<const wrapping::BoneObstacle> obstacles) {
    const auto& mesh = model.find_mesh(muscle.mesh_part)->mesh;
    const wrapping::MuscleDeformer d(mesh, current_lines(model, muscle, rest_motions, {}), muscle.origin_area,
                                     muscle.insertion_area, options);
    return d.deform(current_lines(model, muscle, motions, q), motions[region_index(model, muscle.origin_region)],
                    motions[region_index(model, muscle.insertion_region)], obstacles);
  };
  const auto& iliacus = *model.find_muscle("iliacus_r");
  const auto& psoas = *model.find_muscle("psoas_r");
  geometry::TriangleMesh iliacus_now = model.find_mesh(iliacus.mesh_part)->mesh;
  iliacus_now.vertices = deformed(iliacus, {}, {}).vertices;
  const geometry::AabbTree iliacus_tree(iliacus_now);
  const wrapping::BoneObstacle neighbour[] = {{&iliacus_tree, {}}};
  const auto off = deformed(psoas, {}, neighbour);
  const auto on = deformed(psoas, {.bone_impenetrability = true}, neighbour);
  const auto n = double(model.find_mesh(psoas.mesh_part)->mesh.vertex_count());
  std::printf("psoas vertices inside the deformed iliacus at 60 deg: %d (%.2f %%) alone, %d (%.2f %%) with it as an "
              "obstacle; inverted %d, volume error %.1e %%\n",
              off.penetrating_vertices, 100 * off.penetrating_vertices / n, on.penetrating_vertices,
              100 * on.penetrating_vertices / n, on.inverted_triangles, on.volume_error_percent);
  EXPECT_GT(off.penetrating_vertices, 0) << "the case must have an overlap to remove";
  EXPECT_LE(on.penetrating_vertices, 0.005 * n);
  EXPECT_LE(std::abs(on.volume_error_percent), 0.05);
  EXPECT_NEAR(measured_volume_error_percent(on, model.find_mesh(psoas.mesh_part)->mesh), on.volume_error_percent, 1e-6);
}

using msk::test_data::expect_invalid;

TEST(MuscleDeformation, RejectsBadInput) {
  const auto model = model::make_phantom_model();
  const auto& muscle = model.muscles.front();
  const auto& mesh = model.find_mesh(muscle.mesh_part)->mesh;
  const auto lines = current_lines(model, muscle, model::region_motions(model, {}), {});
  geometry::TriangleMesh open = mesh;
  open.triangles.conservativeResize(open.triangles.rows() - 1, 3);
  expect_invalid([&] { wrapping::MuscleDeformer(open, lines, muscle.origin_area, muscle.insertion_area); },
                 "not closed");
  expect_invalid([&] { wrapping::MuscleDeformer(mesh, {}, muscle.origin_area, muscle.insertion_area); },
                 "no lines");
  expect_invalid([&] { wrapping::MuscleDeformer(mesh, {{lines[0][0]}}, muscle.origin_area, muscle.insertion_area); },
                 "at least 2 points");
  expect_invalid([&] { wrapping::MuscleDeformer(mesh, lines, {}, muscle.insertion_area); }, "origin area");
  const wrapping::MuscleDeformer d(mesh, lines, muscle.origin_area, muscle.insertion_area);
  expect_invalid([&] { d.deform({lines[0], lines[0]}, {}, {}); }, "2 current lines for 1 rest lines");
  expect_invalid([&] { d.deform({}, {}, {}); }, "0 current lines");
  model::Pose nan;
  nan.translation.x() = std::numeric_limits<double>::quiet_NaN();
  expect_invalid([&] { d.deform(lines, nan, {}); }, "origin motion is not finite");
  model::Pose scaled;
  scaled.rotation.coeffs() *= 2;
  expect_invalid([&] { d.deform(lines, {}, scaled); }, "not a unit quaternion");
  auto bad = lines;
  bad[0][1].y() = std::numeric_limits<double>::infinity();
  expect_invalid([&] { d.deform(bad, {}, {}); }, "line 0: resample_polyline: point 1 is not finite");
}

}  // namespace
