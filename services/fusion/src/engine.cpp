#include <fusion/engine.hpp>
#include <kinematics/ik_tasks.hpp>
#include <model/joint_angles.hpp>

#include "model_index.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace msk::fusion {

using detail::region_index;

struct FusionEngine::State {
  model::PatientModel model;
  std::vector<std::string> names;
  double rate_hz;
  FusionOptions options;
  MarkerModel markers;
  std::unique_ptr<FrameRegistrar> registrar;
  std::optional<CalibrationResult> calibration;
  io::MarkerTrial calibration_frames;          ///< stream frames buffered for calibration, sized once
  Eigen::Index calibration_rows = 0;           ///< rows of calibration_frames filled so far
  std::map<std::string, size_t> stream_index;  ///< marker name -> position in the stream
  std::vector<std::optional<JointCentreEstimate>> functional, functional_sphere;
  std::vector<MarkerTrajectories> window;  ///< per joint: child markers in the parent frame
  std::vector<int> window_frames;
  std::vector<std::pair<int, int>> joint_regions;  ///< parent, child region index
  std::optional<ModelSkeleton> skeleton;
  std::unique_ptr<MotionRetargeter> retargeter;
  FusionFrame frame;
  uint64_t processed = 0;
  // Inverse kinematics mode.
  std::shared_ptr<const InverseKinematicsModel> ik_model;
  std::unique_ptr<kinematics::InverseKinematics> ik;
  std::vector<size_t> ik_stream_marker;            ///< per marker task, its stream position
  std::vector<Eigen::Index> ik_file_column;        ///< per coordinate task, its coordinate file column (-1: none)
  std::vector<int> ik_task_body;                   ///< per marker task, the body its marker is on
  std::vector<int> region_body;                    ///< per region, its body in the multibody
  std::vector<std::vector<int>> joint_coordinate;  ///< per joint, per coordinate: its index in q (-1: none)
  kinematics::MultibodyPose ik_pose;
  std::vector<Eigen::Vector3d> ik_observed;
  std::vector<uint8_t> ik_valid;
  std::string solver_note;

  bool needs_calibration() const { return !options.calibration.clusters.empty() && !calibration; }
  void calibrate(const io::MarkerTrial& trial);
  void buffer_for_calibration(std::span<const Eigen::Vector3d> p, std::span<const uint8_t> v);
  void collect_functional(std::span<const Eigen::Vector3d> p, std::span<const uint8_t> v);
  void fill_joints();
  void retarget();
  void choose_solver();
  void set_up_inverse_kinematics();
  void solve_inverse_kinematics(std::span<const Eigen::Vector3d> p, std::span<const uint8_t> v);
};

FusionSolver parse_fusion_solver(std::string_view name) {
  if (name == "auto") return FusionSolver::automatic;
  if (name == "ik") return FusionSolver::inverse_kinematics;
  if (name == "registration") return FusionSolver::registration;
  throw std::invalid_argument("solver '" + std::string(name) + "': expected auto, ik or registration");
}

FusionEngine::FusionEngine(model::PatientModel model, std::vector<std::string> marker_names, double frame_rate_hz,
                           FusionOptions options, const io::MarkerTrial* static_trial)
    : s_(std::make_unique<State>()) {
  State& s = *s_;
  s.model = std::move(model);
  s.names = std::move(marker_names);
  s.rate_hz = frame_rate_hz > 0 ? frame_rate_hz : 100.0;
  s.options = std::move(options);
  s.markers = make_marker_model(s.model, s.names, s.options.markers);
  for (size_t i = 0; i < s.names.size(); ++i) s.stream_index.emplace(s.names[i], i);
  s.registrar = std::make_unique<FrameRegistrar>(s.model, s.markers, s.names, s.options.registration);
  for (const auto& j : s.model.joints) {
    const int p = region_index(s.model, j.parent_region), c = region_index(s.model, j.child_region);
    // A joint to the ground (an OpenSim free joint) has no parent region: not a joint of the output.
    if (j.parent_region.empty()) {
      s.joint_regions.emplace_back(-1, c);
      continue;
    }
    if (p < 0 || c < 0) throw std::invalid_argument("joint " + j.name + " links regions that are not in the model");
    s.joint_regions.emplace_back(p, c);
  }
  s.choose_solver();
  s.functional.resize(s.model.joints.size());
  s.functional_sphere.resize(s.model.joints.size());
  s.window.resize(s.model.joints.size());
  s.window_frames.assign(s.model.joints.size(), 0);
  if (s.options.retarget) {
    s.skeleton = make_model_skeleton(s.model, s.options.skeleton);
    RetargetingConstraints c{.segment_lengths = s.skeleton->rest_lengths(),
                             .step_length_scale = s.options.step_length_scale};
    for (const auto& name : s.options.foot_points) {
      const int p = s.skeleton->skeleton.index(name);
      if (p < 0) throw std::invalid_argument("retargeting: foot point " + name + " is not a skeleton point");
      c.feet.push_back({.point = p, .contact_height_m = s.options.contact_height_m});
    }
    s.retargeter = std::make_unique<MotionRetargeter>(s.skeleton->skeleton, std::move(c), s.options.retargeting);
  }
  if (static_trial && !s.options.calibration.clusters.empty()) s.calibrate(*static_trial);
  if (s.needs_calibration()) {
    const auto& c = s.options.calibration;
    s.calibration_frames.resize(c.first_frame + (c.frame_count > 0 ? c.frame_count : 20),
                                static_cast<Eigen::Index>(s.names.size()));
    s.calibration_frames.marker_names = s.names;
    s.calibration_frames.frame_rate_hz = s.rate_hz;
    s.calibration_frames.source = "the first frames of the stream";
  }
}

FusionEngine::~FusionEngine() = default;
FusionEngine::FusionEngine(FusionEngine&&) noexcept = default;
FusionEngine& FusionEngine::operator=(FusionEngine&&) noexcept = default;

void FusionEngine::State::calibrate(const io::MarkerTrial& trial) {
  calibration = calibrate_clusters(model, markers, trial, options.calibration);
  markers = calibration->markers;
  registrar = std::make_unique<FrameRegistrar>(model, markers, names, options.registration);
  if (ik && !options.inverse_kinematics) {
    // The clusters' markers join the model's: the same solution so far, more markers from now.
    const Eigen::VectorXd q = frame.inverse_kinematics ? frame.inverse_kinematics->q : Eigen::VectorXd();
    set_up_inverse_kinematics();
    if (q.size() > 0) ik->set_start(q);
  }
}

void FusionEngine::State::buffer_for_calibration(std::span<const Eigen::Vector3d> p, std::span<const uint8_t> v) {
  io::MarkerTrial& t = calibration_frames;
  const Eigen::Index row = calibration_rows++;
  t.times_s[static_cast<size_t>(row)] = static_cast<double>(row) / rate_hz;
  for (size_t m = 0; m < names.size(); ++m)
    if (v[m] && p[m].allFinite()) t.set_position(row, static_cast<Eigen::Index>(m), p[m]);
  if (calibration_rows == t.frame_count()) calibrate(t);
}

void FusionEngine::State::collect_functional(std::span<const Eigen::Vector3d> p, std::span<const uint8_t> v) {
  for (size_t j = 0; j < joint_regions.size(); ++j) {
    if (functional[j] || joint_regions[j].first < 0) continue;
    const auto [pi, ci] = joint_regions[j];
    const auto& parent = frame.regions[static_cast<size_t>(pi)];
    const auto& child = frame.regions[static_cast<size_t>(ci)];
    if (parent.quality == PoseQuality::unsolved || child.quality == PoseQuality::unsolved) continue;
    const TrackedRegion* tr = markers.find(model.regions[static_cast<size_t>(ci)].name);
    auto& w = window[j];
    w.resize(tr->markers.size());
    const model::Pose inv = parent.motion.inverse();
    for (size_t k = 0; k < tr->markers.size(); ++k) {
      const size_t idx = stream_index.at(tr->markers[k].marker);
      if (v[idx] && p[idx].allFinite()) w[k].push_back(inv * p[idx]);
    }
    if (++window_frames[j] < options.functional_window_frames) continue;
    std::erase_if(w, [](const auto& traj) { return traj.size() < 2; });
    if (w.empty()) continue;
    const auto sphere = fit_joint_centre_sphere(w);
    functional[j] = fit_joint_centre_kirk(w, sphere.converged ? sphere.centre : model.joints[j].centre);
    functional_sphere[j] = sphere;
    w.clear();
  }
}

void FusionEngine::State::fill_joints() {
  size_t n = 0;
  for (const auto& [pi, ci] : joint_regions) n += pi >= 0 ? 1 : 0;
  frame.joints.resize(n);
  size_t k = 0;
  for (size_t j = 0; j < model.joints.size(); ++j) {
    const auto& joint = model.joints[j];
    const auto [pi, ci] = joint_regions[j];
    if (pi < 0) continue;
    JointState& out = frame.joints[k++];
    const auto& parent = frame.regions[static_cast<size_t>(pi)];
    const auto& child = frame.regions[static_cast<size_t>(ci)];
    out.joint = joint.name;
    out.functional = functional[j] && functional[j]->confidence >= options.functional_min_confidence;
    const Eigen::Vector3d c = out.functional ? functional[j]->centre : joint.centre;
    out.centre = parent.motion * c;
    const bool solved = parent.quality != PoseQuality::unsolved && child.quality != PoseQuality::unsolved;
    if (out.functional) {
      out.confidence = solved ? functional[j]->confidence : 0.0;
    } else {
      const double gap = (parent.motion * joint.centre - child.motion * joint.centre).norm();
      out.confidence = solved ? std::exp(-gap / 0.005) : 0.0;
    }
    if (ik) {
      // The solved coordinates themselves; one the OpenSim joint does not have keeps 0.
      const auto& q = frame.inverse_kinematics->q;
      out.coordinates.assign(joint.coordinates.size(), 0.0);
      for (size_t k = 0; k < joint.coordinates.size(); ++k)
        if (const int i = joint_coordinate[j][k]; i >= 0) out.coordinates[k] = q[i];
      continue;
    }
    const std::vector<double> previous = out.coordinates;
    out.coordinates = model::joint_coordinates(joint, parent.motion.inverse() * child.motion, previous);
  }
}

void FusionEngine::State::choose_solver() {
  if (options.inverse_kinematics || options.solver == FusionSolver::inverse_kinematics)
    return set_up_inverse_kinematics();
  if (options.solver == FusionSolver::registration) return;
  const bool jointed =
      std::any_of(joint_regions.begin(), joint_regions.end(), [](const auto& j) { return j.first >= 0; });
  if (!jointed) return;
  if (options.functional_window_frames > 0) {
    solver_note = "per-region registration: functional joint centres are fitted from the regions' free motion";
    return;
  }
  try {
    set_up_inverse_kinematics();
  } catch (const std::exception& e) {
    ik.reset(), ik_model.reset();
    solver_note = std::string("per-region registration: ") + e.what();
  }
}

void FusionEngine::State::set_up_inverse_kinematics() {
  ik_model = options.inverse_kinematics
                 ? options.inverse_kinematics
                 : std::make_shared<const InverseKinematicsModel>(inverse_kinematics_model_of(model, markers));
  const InverseKinematicsModel& m = *ik_model;
  const auto& mb = m.multibody;
  const auto tasks =
      kinematics::ik_tasks(mb, m.setup ? &*m.setup : nullptr, names, m.coordinate_file ? &*m.coordinate_file : nullptr);
  ik_file_column = tasks.file_column;
  if (tasks.markers.empty())
    throw std::invalid_argument("inverse kinematics: no marker of the stream is a marker of the model");
  ik = std::make_unique<kinematics::InverseKinematics>(
      mb, tasks.markers, tasks.coordinates,
      kinematics::InverseKinematicsOptions{
          .accuracy = m.setup ? m.setup->accuracy : 1e-5,
          .constraint_weight = m.setup ? m.setup->constraint_weight : std::numeric_limits<double>::infinity()});
  ik_stream_marker = tasks.trial_marker;
  ik_task_body.clear();
  for (const auto& t : tasks.markers) ik_task_body.push_back(mb.markers()[static_cast<size_t>(t.marker)].body);
  region_body.clear();
  joint_coordinate.clear();
  ik_observed.resize(tasks.markers.size());
  ik_valid.resize(tasks.markers.size());
  for (const auto& r : model.regions) {
    const auto b = mb.body_index(r.name);
    if (!b) throw std::invalid_argument("inverse kinematics: region " + r.name + " is not a body of the OpenSim model");
    region_body.push_back(*b);
  }
  for (const auto& j : model.joints) {
    auto& indices = joint_coordinate.emplace_back();
    for (const auto& c : j.coordinates) indices.push_back(mb.coordinate_index(c.name).value_or(-1));
  }
}

void FusionEngine::State::solve_inverse_kinematics(std::span<const Eigen::Vector3d> p, std::span<const uint8_t> v) {
  for (size_t i = 0; i < ik_stream_marker.size(); ++i) {
    ik_observed[i] = p[ik_stream_marker[i]];
    ik_valid[i] = v[ik_stream_marker[i]];
  }
  // A from_file task aims at the coordinate file's value at this frame's time.
  for (size_t k = 0; k < ik_file_column.size(); ++k)
    if (ik_file_column[k] >= 0)
      ik->set_coordinate_value(k, kinematics::coordinate_file_value(*ik_model->coordinate_file, ik_file_column[k],
                                                                    static_cast<double>(frame.frame_index) / rate_hz));
  const kinematics::InverseKinematicsFrame& solved = ik->solve(ik_observed, ik_valid);
  frame.inverse_kinematics = solved;
  const auto& mb = ik_model->multibody;
  kinematics::pose_at(mb, solved.q, ik_pose);
  frame.regions.resize(model.regions.size());
  for (size_t r = 0; r < model.regions.size(); ++r) {
    const Eigen::Isometry3d& w = ik_pose.body[static_cast<size_t>(region_body[r])];
    const model::Pose body{Eigen::Quaterniond(w.linear()).normalized(), w.translation()};
    RegionEstimate& e = frame.regions[r];
    e.region = model.regions[r].name;
    e.motion = ik_model->bodies_in_model_frame ? body : body * model.regions[r].rest_pose.inverse();
    e.residual_rms = solved.rms;
    e.markers_used = 0;
    for (size_t i = 0; i < ik_task_body.size(); ++i)
      if (!std::isnan(solved.marker_errors[i]) && ik_task_body[i] == region_body[r]) ++e.markers_used;
    // Every body is placed by the whole model, markers on it or not.
    e.quality = solved.converged ? PoseQuality::good : PoseQuality::degraded;
  }
}

void FusionEngine::State::retarget() {
  const auto source = skeleton_points(*skeleton, frame.regions);
  const RetargetedFrame& r = retargeter->step(source, 1.0 / rate_hz);
  const auto motions = region_motions_from_points(*skeleton, frame.regions, r.points);
  for (size_t i = 0; i < motions.size(); ++i) frame.regions[i].motion = motions[i];
  frame.retargeted = true;
  frame.retarget_length_error_m = r.max_length_error_m;
}

const FusionFrame& FusionEngine::process(uint64_t frame_index, std::span<const Eigen::Vector3d> positions,
                                         std::span<const uint8_t> valid) {
  State& s = *s_;
  if (positions.size() != s.names.size() || valid.size() != s.names.size())
    throw std::invalid_argument("fusion: frame " + std::to_string(frame_index) + " has " +
                                std::to_string(positions.size()) + " markers, the stream has " +
                                std::to_string(s.names.size()));
  if (s.needs_calibration()) s.buffer_for_calibration(positions, valid);
  s.frame.frame_index = frame_index;
  if (s.ik)
    s.solve_inverse_kinematics(positions, valid);
  else
    s.frame.regions = s.registrar->solve(positions, valid);
  s.frame.calibrated = !s.needs_calibration();
  if (s.options.functional_window_frames > 0 && s.frame.calibrated) s.collect_functional(positions, valid);
  s.frame.retargeted = false;
  if (s.retargeter) s.retarget();
  s.fill_joints();
  ++s.processed;
  return s.frame;
}

void FusionEngine::set_retargeting(double step_length_scale, bool keep_foot_contacts,
                                   std::vector<double> segment_lengths) {
  if (!s_->retargeter) throw std::invalid_argument("fusion: retargeting is off");
  RetargetingConstraints c = s_->retargeter->constraints();
  c.step_length_scale = step_length_scale;
  c.keep_foot_contacts = keep_foot_contacts;
  if (!segment_lengths.empty()) c.segment_lengths = std::move(segment_lengths);
  s_->retargeter->set_constraints(std::move(c));
}

const model::PatientModel& FusionEngine::model() const { return s_->model; }
const std::vector<std::string>& FusionEngine::marker_names() const { return s_->names; }
double FusionEngine::frame_rate_hz() const { return s_->rate_hz; }
const MarkerModel& FusionEngine::marker_model() const { return s_->markers; }
const std::optional<CalibrationResult>& FusionEngine::calibration() const { return s_->calibration; }
const std::vector<std::optional<JointCentreEstimate>>& FusionEngine::functional_centres() const {
  return s_->functional;
}
const std::vector<std::optional<JointCentreEstimate>>& FusionEngine::functional_sphere_centres() const {
  return s_->functional_sphere;
}
const ModelSkeleton* FusionEngine::skeleton() const { return s_->skeleton ? &*s_->skeleton : nullptr; }
const InverseKinematicsModel* FusionEngine::inverse_kinematics_model() const { return s_->ik_model.get(); }
const kinematics::InverseKinematics* FusionEngine::inverse_kinematics() const { return s_->ik.get(); }
const std::string& FusionEngine::solver_note() const { return s_->solver_note; }

}  // namespace msk::fusion
