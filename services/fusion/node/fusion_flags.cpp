#include <fusion_node/fusion_flags.hpp>

#include <io/marker_file.hpp>
#include <scaling/patient_landmarks.hpp>

#include <sstream>
#include <stdexcept>

namespace msk::fusion {
namespace {

// "REGION=M1,M2,M3" → region and markers.
std::pair<std::string, std::vector<std::string>> parse_cluster(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--cluster '" + text + "': expected REGION=M1,M2,M3");
  std::vector<std::string> markers;
  std::stringstream ss(text.substr(eq + 1));
  for (std::string m; std::getline(ss, m, ',');)
    if (!m.empty()) markers.push_back(m);
  return {text.substr(0, eq), markers};
}

}  // namespace

void FusionFlags::add_to(CLI::App& app) {
  app.add_option("--model-subject", model_subject_, "patient model to follow (default: the first announced)");
  app.add_option("--stream-subject", stream_subject_, "marker stream to fuse (default: any)");
  app.add_option("--mapping", mapping_, "CSV marker,landmark[,kind,offset_mm,weight]: markers named differently");
  app.add_option("--weight", weights_, "NAME=W: weight of a marker in the fit (repeatable)");
  app.add_flag("--include-anatomical", include_anatomical_,
               "also track anatomical landmarks that markers are named after");
  app.add_option("--cluster", clusters_, "REGION=M1,M2,M3: technical cluster calibrated onto REGION (repeatable)");
  app.add_option("--static-trial", static_trial_, "calibrate clusters from this TRC/C3D instead of the first frames");
  app.add_option("--calibration-frames", calibration_frames_, "frames used for cluster calibration");
  app.add_option("--functional-window", functional_window_,
                 "fit functional joint centres after this many frames (0: off)");
  app.add_option("--functional-min-confidence", functional_min_confidence_,
                 "use a functional centre instead of the model's only above this confidence");
  app.add_flag("--retarget", retarget_, "retarget the motion onto the model's skeleton (Kalman filter)");
  app.add_option("--foot", feet_, "skeleton point kept on its footprint while in contact (repeatable)");
  app.add_option("--step-scale", step_scale_, "step length scale of the retargeted motion");
  app.add_option("--outlier-mm", outlier_mm_, "marker residual above which a marker is an outlier (mm)");
  app.add_option("--ik-setup", ik_setup_,
                 "solve each frame by whole-model inverse kinematics with this OpenSim IK setup (its marker weights, "
                 "coordinate tasks, accuracy, time range for the files; its model_file unless --osim)")
      ->check(CLI::ExistingFile);
  app.add_option("--osim", osim_,
                 "solve each frame by inverse kinematics on this OpenSim model (every marker weighs 1 without "
                 "--ik-setup); the patient model on the bus must be the one made from it")
      ->check(CLI::ExistingFile);
  app.add_option("--solver", solver_,
                 "without --ik-setup/--osim: 'ik' solves each frame by whole-model inverse kinematics on the patient "
                 "model from the bus (its joints, the root free, the tracked markers and their weights), "
                 "'registration' each region by rigid registration, 'auto' by inverse kinematics for a model with "
                 "joints unless --functional-window is given")
      ->check(CLI::IsMember({"auto", "ik", "registration"}))
      ->capture_default_str();
}

FusionNodeOptions FusionFlags::node_options() const {
  FusionNodeOptions o{.model_subject = model_subject_, .stream_subject = stream_subject_};
  o.fusion.registration.outlier_threshold_m = outlier_mm_ * 1e-3;
  o.fusion.markers.include_anatomical = include_anatomical_;
  if (!mapping_.empty())
    for (const auto& m : scaling::read_marker_mapping(mapping_))
      o.fusion.markers.assignments.push_back({m.marker, m.landmark, m.weight, m.skin_offset_m});
  for (const auto& w : weights_) {
    const auto eq = w.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--weight '" + w + "': expected NAME=W");
    o.fusion.markers.weights[w.substr(0, eq)] = std::stod(w.substr(eq + 1));
  }
  for (const auto& c : clusters_) o.fusion.calibration.clusters.insert(parse_cluster(c));
  o.fusion.calibration.frame_count = calibration_frames_;
  if (!static_trial_.empty()) o.static_trial = io::read_marker_file(static_trial_);
  o.fusion.functional_window_frames = functional_window_;
  o.fusion.functional_min_confidence = functional_min_confidence_;
  o.fusion.retarget = retarget_;
  o.fusion.foot_points = feet_;
  o.fusion.step_length_scale = step_scale_;
  o.fusion.inverse_kinematics = load_inverse_kinematics(ik_setup_, osim_);
  if (solver_ != "auto" && o.fusion.inverse_kinematics)
    throw std::invalid_argument("--solver " + solver_ +
                                " solves on the bus model; --ik-setup and --osim on an OpenSim model: one of them");
  o.fusion.solver = parse_fusion_solver(solver_);
  return o;
}

}  // namespace msk::fusion
