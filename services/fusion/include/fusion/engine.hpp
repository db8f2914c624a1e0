#pragma once
/// \file The fusion pipeline of one marker stream against one patient model: registration
/// per frame, optional cluster calibration (from a static trial or the stream's first
/// frames), functional joint centres after a window of frames, joint coordinates, and
/// optional Kalman retargeting onto the model's skeleton. No bus: the node drives it.
#include <fusion/calibration.hpp>
#include <fusion/inverse_kinematics_mode.hpp>
#include <fusion/joint_centre.hpp>
#include <fusion/marker_model.hpp>
#include <fusion/model_skeleton.hpp>
#include <fusion/registration.hpp>
#include <fusion/retargeting.hpp>
#include <io/marker_trial.hpp>
#include <kinematics/inverse.hpp>
#include <model/patient_model.hpp>

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace msk::fusion {

/// A joint at one frame.
struct JointState {
  std::string joint;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< lab frame (m), placed by the parent
  /// 0..1: the functional estimate's confidence, or, for the model's centre,
  /// exp(-gap / 5 mm) with gap the distance between the parent's and the child's placement.
  double confidence = 0;
  std::vector<double> coordinates;  ///< rad, in the joint's coordinate order
  bool functional = false;          ///< the centre is the functional (Kirk) estimate
};

/// The output of one frame.
struct FusionFrame {
  uint64_t frame_index = 0;
  std::vector<RegionEstimate> regions;  ///< model region order
  std::vector<JointState> joints;       ///< the model's joints between two regions, in model order
  bool calibrated = false;              ///< clusters calibrated (or none asked for)
  bool retargeted = false;
  double retarget_length_error_m = 0;
  /// With inverse kinematics: every coordinate of the OpenSim model (its order; rad, m) and
  /// the marker errors as OpenSim reports them.
  std::optional<kinematics::InverseKinematicsFrame> inverse_kinematics;
};

/// How fusion solves each frame when no OpenSim model is given for inverse kinematics.
enum class FusionSolver {
  /// Inverse kinematics for a model with a joint between two regions, unless functional joint
  /// centres are asked for (they are fitted from the regions' free relative motion, which
  /// inverse kinematics does not have) or the model cannot be solved so (the reason is kept:
  /// FusionEngine::solver_note); per-region registration otherwise.
  automatic,
  /// Per-region rigid registration (seed 000's first step); joints from the regions' poses.
  registration,
  /// Whole-model inverse kinematics on the patient model itself (inverse_kinematics_model_of:
  /// its joints, the root free, the tracked markers and weights; made again once clusters are
  /// calibrated).
  inverse_kinematics,
};

/// "auto", "ik" or "registration" as a FusionSolver (msk-fusion's --solver).
/// \throws std::invalid_argument naming anything else.
FusionSolver parse_fusion_solver(std::string_view name);

/// Settings of the pipeline.
struct FusionOptions {
  MarkerModelOptions markers;
  RegistrationOptions registration;
  /// Clusters to calibrate; with no static trial given, from the stream's frames
  /// first_frame .. first_frame + frame_count (counted from the first frame processed).
  CalibrationOptions calibration;
  /// Frames (with parent and child solved) after which functional joint centres are fitted
  /// and used; 0: the model's centres throughout.
  int functional_window_frames = 0;
  /// A functional centre replaces the model's only with at least this confidence (a walk
  /// alone hardly moves the hip out of one plane: the centre along the flexion axis is then
  /// not determined and is reported but not used).
  double functional_min_confidence = 0.5;
  bool retarget = false;
  ModelSkeletonOptions skeleton;
  std::vector<std::string> foot_points;  ///< skeleton point names constrained to the floor
  RetargetingOptions retargeting;
  double contact_height_m = 0.1;
  double step_length_scale = 1.0;
  /// Solve each frame by whole-model inverse kinematics instead of per-region registration:
  /// the regions' poses are the bodies' at the solved coordinates, the joints' coordinates
  /// are the solved ones. The patient model's regions must be the OpenSim model's bodies.
  std::shared_ptr<const InverseKinematicsModel> inverse_kinematics;
  /// Without an OpenSim model, how frames are solved (see FusionSolver).
  FusionSolver solver = FusionSolver::automatic;
};

/// The fusion pipeline. Valid once constructed.
class FusionEngine {
 public:
  /// \throws std::invalid_argument naming the marker, region or landmark that does not fit
  ///   (see make_marker_model, FrameRegistrar, calibrate_clusters, make_model_skeleton).
  FusionEngine(model::PatientModel model, std::vector<std::string> marker_names, double frame_rate_hz,
               FusionOptions options, const io::MarkerTrial* static_trial = nullptr);
  ~FusionEngine();
  FusionEngine(FusionEngine&&) noexcept;
  FusionEngine& operator=(FusionEngine&&) noexcept;

  /// Fuses one frame: one position (m, lab) and one validity flag per stream marker.
  /// \throws std::invalid_argument when the sizes do not match the stream.
  const FusionFrame& process(uint64_t frame_index, std::span<const Eigen::Vector3d> positions,
                             std::span<const uint8_t> valid);

  /// Changes the retargeting constraints from the next frame: step-length scale, whether
  /// footprints are kept, and (when non-empty) the target segment lengths per skeleton point.
  /// \throws std::invalid_argument when retargeting is off or the values are invalid.
  void set_retargeting(double step_length_scale, bool keep_foot_contacts, std::vector<double> segment_lengths = {});

  const model::PatientModel& model() const;
  const std::vector<std::string>& marker_names() const;
  /// The stream's frame rate (Hz; 100 when the marker set gave none).
  double frame_rate_hz() const;
  const MarkerModel& marker_model() const;
  /// The calibration result once clusters were calibrated.
  const std::optional<CalibrationResult>& calibration() const;
  /// Functional joint-centre estimates (parent rest frame), per model joint once fitted.
  const std::vector<std::optional<JointCentreEstimate>>& functional_centres() const;
  /// The sphere-fit estimates of the same windows, for comparison.
  const std::vector<std::optional<JointCentreEstimate>>& functional_sphere_centres() const;
  const ModelSkeleton* skeleton() const;
  /// The model inverse kinematics solves on (the OpenSim model given, or the one made from the
  /// patient model), or null without inverse kinematics.
  const InverseKinematicsModel* inverse_kinematics_model() const;
  /// Why an automatic choice is registration although the model has joints (empty otherwise).
  const std::string& solver_note() const;
  /// The inverse kinematics solver (its tasks and model), or null without inverse kinematics.
  const kinematics::InverseKinematics* inverse_kinematics() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace msk::fusion
