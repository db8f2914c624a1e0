// The wrapping benchmark's inputs: the LHDL hip over hip_flexion.mot, the phantom over a
// synthetic flexion sweep, each frame's wrapped lines from the LineOfActionSolver.
#include "sweep.hpp"

#include <atlas/manifest.hpp>
#include <io/mot.hpp>
#include <model/kinematics.hpp>
#include <model/phantom.hpp>
#include <wrapping/lines.hpp>

#include <numbers>
#include <stdexcept>

namespace bench {
namespace fs = std::filesystem;
namespace {

/// Fills rest lines and every frame's lines from the solver; frames carry motions and
/// coordinates already.
void solve_lines(Sweep& s) {
  msk::wrapping::LineOfActionSolver rest_solver(s.model);
  const auto& rest = rest_solver.solve(msk::model::region_motions(s.model, {}), {});
  for (const auto& m : rest) {
    if (!m.error.empty()) throw std::runtime_error("bench: rest lines of " + m.muscle + ": " + m.error);
    Lines lines;
    for (const auto& l : m.lines) lines.push_back(l.points);
    s.rest_lines.push_back(std::move(lines));
  }
  msk::wrapping::LineOfActionSolver solver(s.model);
  for (auto& f : s.frames)
    for (const auto& m : solver.solve(f.region_motions, f.coordinates)) {
      if (!m.error.empty()) throw std::runtime_error("bench: lines of " + m.muscle + ": " + m.error);
      Lines lines;
      for (const auto& l : m.lines) lines.push_back(l.points);
      f.lines.push_back(std::move(lines));
    }
}

void add_bone(Sweep& s, const std::string& region, const std::string& mesh) {
  const auto* part = s.model.find_mesh(mesh);
  if (part == nullptr) throw std::runtime_error("bench: the model has no mesh " + mesh);
  s.bones[region] = std::make_unique<msk::geometry::AabbTree>(part->mesh);
}

}  // namespace

size_t Sweep::region(const std::string& name) const {
  for (size_t i = 0; i < model.regions.size(); ++i)
    if (model.regions[i].name == name) return i;
  throw std::invalid_argument("bench: no region " + name);
}

Sweep lhdl_sweep(const fs::path& data, const fs::path& repo) {
  Sweep s;
  s.name = "lhdl_hip";
  s.input = "LHDL hip atlas (4 muscles) over lhdl-hip/kinematics/hip_flexion.mot";
  s.model = msk::atlas::resolve_manifest(repo / "atlas" / "lhdl_hip.textproto", {.data_root = data});
  const auto trial = msk::io::read_mot(data / "lhdl-hip" / "kinematics" / "hip_flexion.mot");
  for (Eigen::Index r = 0; r < trial.row_count(); ++r) {
    SweepFrame f;
    for (size_t c = 0; c < trial.names.size(); ++c)
      if (!trial.translational[c]) f.coordinates[trial.names[c]] = trial.values(r, static_cast<Eigen::Index>(c));
    f.region_motions = msk::model::region_motions(s.model, f.coordinates);
    s.frames.push_back(std::move(f));
  }
  solve_lines(s);
  add_bone(s, "pelvis", "pelvis");
  add_bone(s, "femur_r", "femur_r");
  return s;
}

Sweep phantom_sweep(int frames) {
  Sweep s;
  s.name = "phantom";
  s.input = "phantom (3 muscles) over a hip flexion sweep -10..60 deg";
  s.model = msk::model::make_phantom_model();
  constexpr double kDeg = std::numbers::pi / 180;
  for (int k = 0; k < frames; ++k) {
    SweepFrame f;
    f.coordinates["hip_flexion_r"] = (-10 + 70.0 * k / std::max(frames - 1, 1)) * kDeg;
    f.region_motions = msk::model::region_motions(s.model, f.coordinates);
    s.frames.push_back(std::move(f));
  }
  solve_lines(s);
  for (const auto& part : s.model.meshes)
    if (part.kind == msk::model::PartKind::bone)
      s.bones[part.region] = std::make_unique<msk::geometry::AabbTree>(part.mesh);
  return s;
}

}  // namespace bench
