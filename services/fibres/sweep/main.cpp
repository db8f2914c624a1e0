// msk-fibres-sweep: decomposes a model's muscles into fibres and drives them through a joint sweep
// (an OpenSim .mot): embedded in the surface deformed along the wrapped lines of action
// (default; moment arms −∂l/∂q through the deformation at each pose), or in kinematic mode (the
// two-bone blend, moment arms by tendon excursion); writes every fibre's length and moment arm
// as CSV, a plot of moment arm against angle as SVG, and prints each muscle's min / max / mean
// (sd) moment arm next to seed 001 Table 2 where the seed has the muscle and task, and next to
// them its lines of action's moment arms by OpenSim's definition (−∂l/∂q, wrapping::MomentArmSolver).
#include "embedded_sweep.hpp"

#include <atlas/bundle.hpp>
#include <atlas/manifest.hpp>
#include <fibres/decomposition.hpp>
#include <fibres/export.hpp>
#include <fibres/joint_sweep.hpp>
#include <io/mot.hpp>
#include <model/joint_angles.hpp>
#include <model/kinematics.hpp>
#include <model/phantom.hpp>
#include <wrapping/lines.hpp>
#include <wrapping/moment_arms.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>

namespace {

using namespace msk;
namespace fs = std::filesystem;

struct Inputs {
  std::string manifest, bundle, data_root, mot, coordinate, out_dir = ".", osim, osim_base;
  bool phantom = false;
  std::vector<std::string> muscles;
  int fibres = 100, segments = 15;
  std::string kind = "parallel";
  std::string mode = "embedded";
};

model::PatientModel load_model(const Inputs& in) {
  if (in.phantom) return model::make_phantom_model();
  if (!in.bundle.empty()) return atlas::read_bundle(in.bundle);
  if (in.manifest.empty()) throw std::invalid_argument("give --manifest, --bundle or --phantom");
  return atlas::resolve_manifest(in.manifest, {.data_root = in.data_root});
}

void print_summary(const fibres::MuscleSweep& s) {
  const auto ours = fibres::summarise(s);
  std::printf("%-20s %-18s %6.1f %6.1f %6.1f (%.1f)", s.coordinate.c_str(), s.muscle.c_str(), 100 * ours.min,
              100 * ours.max, 100 * ours.mean, 100 * ours.sd);
  if (const auto seed = fibres::seed_table2(s.muscle, s.coordinate))
    std::printf("   | seed 001: %6.1f %6.1f %6.1f (%.1f)", 100 * seed->min, 100 * seed->max, 100 * seed->mean,
                100 * seed->sd);
  std::printf("\n");
}

/// Per line of each muscle, its moment arm about `coordinate` at every pose (m).
std::map<std::string, std::vector<double>> line_moment_arms(const model::PatientModel& model,
                                                            const fibres::SweepPoses& poses,
                                                            const std::string& coordinate) {
  wrapping::LineOfActionSolver lines(model);
  const wrapping::MomentArmSolver arms(model);
  const auto& names = arms.coordinates();
  const auto at = std::find(names.begin(), names.end(), coordinate);
  if (at == names.end()) throw std::invalid_argument("coordinate " + coordinate + " is not of a joint of the model");
  const auto k = static_cast<size_t>(at - names.begin());
  std::map<std::string, std::vector<double>> out;
  for (const auto& pose : poses) {
    const auto motions = model::region_motions(model, pose);
    const auto q = model::coordinate_values(model, motions);
    for (const auto& mu : lines.solve(motions, q)) {
      if (!mu.error.empty()) throw std::invalid_argument(mu.error);
      for (const auto& l : mu.lines) out[mu.muscle + "/" + l.name].push_back(arms.moment_arms(l, motions, q)[k]);
    }
  }
  return out;
}

/// The lines of `muscle`: min, max and mean of each line's moment arm over the sweep (cm).
void print_lines(const std::map<std::string, std::vector<double>>& arms, const std::string& muscle) {
  for (const auto& [key, r] : arms) {
    if (key.rfind(muscle + "/", 0) != 0) continue;
    double sum = 0;
    for (const double x : r) sum += x;
    std::printf("%-20s   line %-14s %6.1f %6.1f %6.1f   (-dl/dq)\n", "", key.substr(muscle.size() + 1).c_str(),
                100 * *std::min_element(r.begin(), r.end()), 100 * *std::max_element(r.begin(), r.end()),
                100 * sum / static_cast<double>(r.size()));
  }
}

int run(const Inputs& in) {
  const auto model = load_model(in);
  const auto poses = fibres::sweep_poses(io::read_mot(in.mot));
  const auto kind = fibres::parse_template_kind(in.kind);
  std::vector<fibres::MuscleSweep> sweeps;
  std::vector<fibres::MuscleFibres> exported;
  const auto lines = line_moment_arms(model, poses, in.coordinate);
  std::printf("%-20s %-18s moment arm (cm): min, max, mean (sd over fibres)\n", "coordinate", "muscle");
  for (const auto& muscle : model.muscles) {
    if (!in.muscles.empty() && std::find(in.muscles.begin(), in.muscles.end(), muscle.name) == in.muscles.end())
      continue;
    const auto* part = model.find_mesh(muscle.mesh_part);
    if (part == nullptr)
      throw std::invalid_argument("muscle " + muscle.name + " has no mesh '" + muscle.mesh_part + "'");
    const auto set = fibres::decompose(part->mesh, muscle.origin_area, muscle.insertion_area,
                                       {.fibres = in.fibres, .segments = in.segments, .kind = kind});
    const double a = fibres::seed_blending_parameter(muscle.name);
    exported.push_back({.muscle = muscle.name, .rest = fibres::rest_frame(set), .blending_parameter = a});
    size_t steps = 0;
    if (in.mode == "embedded") {
      auto s = fibres::sweep::embedded_sweep(model, muscle, set, poses, in.coordinate);
      steps = s.steps;
      sweeps.push_back(std::move(s));
    } else {
      sweeps.push_back(fibres::sweep_muscle(model, muscle, exported.back().rest, a, poses, in.coordinate));
    }
    print_summary(sweeps.back());
    if (steps > 0)
      std::printf("%-20s   %zu of %zu fibre-poses one-sided: the surface steps within +-1e-3 rad there\n", "", steps,
                  static_cast<size_t>(sweeps.back().moment_arms_m.size()));
    print_lines(lines, muscle.name);
  }
  if (sweeps.empty()) throw std::invalid_argument("no muscle to sweep");
  fs::create_directories(in.out_dir);
  const std::string stem = fs::path(in.mot).stem().string();
  fibres::write_sweep_csv(fs::path(in.out_dir) / (stem + ".csv"), sweeps);
  fibres::write_moment_arm_svg(fs::path(in.out_dir) / (stem + ".svg"), sweeps, stem + ": fibre moment arms");
  std::printf("wrote %s/%s.csv and %s.svg\n", in.out_dir.c_str(), stem.c_str(), stem.c_str());
  if (!in.osim.empty()) {
    fibres::write_fibres_osim(in.osim, model, exported, {.base_document = in.osim_base});
    std::printf("wrote %s: one path actuator per fibre\n", in.osim.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Inputs in;
  CLI::App app{"msk-fibres-sweep: fibre lengths and moment arms over a joint sweep"};
  app.add_option("--manifest", in.manifest, "atlas manifest (.textproto) of the model");
  app.add_option("--data-root", in.data_root, "the manifest's data root (default $MSK_DATA_ROOT)");
  app.add_option("--bundle", in.bundle, "model bundle (.mskb)");
  app.add_flag("--phantom", in.phantom, "the built-in phantom model");
  app.add_option("--mot", in.mot, "OpenSim .mot of the sweep")->required();
  app.add_option("--coordinate", in.coordinate, "coordinate the moment arms are about, e.g. hip_flexion_r")->required();
  app.add_option("--muscle", in.muscles, "muscles to sweep (default: all)");
  app.add_option("--fibres", in.fibres, "fibres per muscle");
  app.add_option("--segments", in.segments, "segments per fibre");
  app.add_option("--mode", in.mode,
                 "embedded: the fibres on the surface deformed along the wrapped lines, moment arms -dl/dq through the "
                 "deformation; kinematic: the two-bone blend of seed 001, moment arms by tendon excursion")
      ->check(CLI::IsMember({"embedded", "kinematic"}))
      ->capture_default_str();
  app.add_option("--template", in.kind, "fibre template: parallel, pennate, curved or fanned");
  app.add_option("--out-dir", in.out_dir, "where <mot stem>.csv and .svg go");
  app.add_option("--osim", in.osim, "also write the fibres as an OpenSim model (one PathActuator per fibre)");
  app.add_option("--osim-base", in.osim_base, "the .osim the actuators are added to (default: a minimal model)");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(in);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-fibres-sweep: %s\n", e.what());
    return 1;
  }
}
