#pragma once
/// \file Kalman-filter motion retargeting with kinematic constraints (seed 000 §4, after the
/// retargeting filter of its reference 27 with only the kinematic constraints kept). The
/// state is the 3D position of every skeleton point (joint centres and end points). Each
/// frame: predict with the source motion's displacement, update with the source pose
/// re-proportioned to the target skeleton (a pseudo-measurement: same segment directions,
/// target lengths, root height scaled by leg length), then an iterated extended Kalman
/// update that enforces the constraints — the target skeleton's segment lengths and, while a
/// source foot is on the ground, the target foot at the source's contact point (scaled by
/// the step-length factor). Constraints can be replaced between frames.
#include <Eigen/Core>

#include <span>
#include <string>
#include <vector>

namespace msk::fusion {

/// Points linked in a tree: every non-root point has a parent (the segment parent → point).
struct Skeleton {
  std::vector<std::string> points;
  std::vector<int> parent;  ///< one per point; -1 for the root
  /// Index of `name`, or -1.
  int index(const std::string& name) const;
};

/// A point that touches the ground (ankle, heel, toe).
struct FootPoint {
  int point = -1;
  /// The source point is in contact while its height above the ground is below this (m)...
  double contact_height_m = 0.1;
  /// ...and its speed below this (m/s).
  double contact_speed_m_s = 0.3;
};

/// The kinematic constraints; replaceable while a stream runs.
struct RetargetingConstraints {
  std::vector<double> segment_lengths;  ///< target length per point (parent → point), m; roots ignored
  std::vector<FootPoint> feet;
  bool keep_foot_contacts = true;
  /// Contact points are placed at first_contact + scale (contact - first_contact) in the
  /// ground plane: 1 keeps the source's footprints, 0.9 shortens every step by 10 %.
  double step_length_scale = 1.0;
};

/// Filter settings.
struct RetargetingOptions {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double ground_height_m = 0.0;      ///< height of the floor along `up` (m)
  double process_noise_m = 0.01;     ///< per-frame state noise beyond the source displacement
  double source_noise_m = 0.02;      ///< trust in the re-proportioned source pose
  double constraint_noise_m = 1e-4;  ///< how exactly constraints are met
  int iterations = 10;               ///< iterated-EKF steps per frame (stops early)
};

/// One retargeted frame.
struct RetargetedFrame {
  std::vector<Eigen::Vector3d> points;           ///< target skeleton, lab frame (m)
  std::vector<bool> in_contact;                  ///< per constraint foot
  std::vector<Eigen::Vector3d> contact_targets;  ///< per constraint foot (meaningful while in contact)
  double max_length_error_m = 0;                 ///< largest |segment length - target|
  double max_contact_error_m = 0;                ///< largest distance of a contact foot from its target
  int iterations = 0;
};

/// The retargeting filter. One object per stream; `step` once per frame in time order.
class MotionRetargeter {
 public:
  /// \throws std::invalid_argument when the skeleton's parents are not a tree over its points,
  ///   or the constraints do not fit it (see set_constraints).
  MotionRetargeter(Skeleton skeleton, RetargetingConstraints constraints, const RetargetingOptions& options = {});

  /// Replaces the constraints from the next frame on (footprints already placed are kept).
  /// \throws std::invalid_argument when there is not one positive finite length per point,
  ///   a foot index is out of range, or the step scale is not positive and finite.
  void set_constraints(RetargetingConstraints constraints);
  const RetargetingConstraints& constraints() const { return constraints_; }

  /// Retargets one source frame (one position per skeleton point, lab frame, m) taken `dt_s`
  /// seconds after the previous one.
  /// \throws std::invalid_argument when the point count differs or a point is not finite.
  const RetargetedFrame& step(std::span<const Eigen::Vector3d> source, double dt_s);

  /// Starts over (the next frame initialises the filter).
  void reset();
  const Skeleton& skeleton() const { return skeleton_; }

 private:
  Eigen::VectorXd reproportioned(std::span<const Eigen::Vector3d> source) const;
  void detect_contacts(std::span<const Eigen::Vector3d> source, double dt_s);
  void enforce_constraints();

  Skeleton skeleton_;
  RetargetingConstraints constraints_;
  RetargetingOptions options_;
  std::vector<int> order_;  ///< parents first
  Eigen::VectorXd x_, prior_prev_;
  Eigen::MatrixXd p_;
  std::vector<Eigen::Vector3d> source_prev_;
  std::vector<bool> contact_;
  std::vector<Eigen::Vector3d> contact_target_;
  bool have_first_contact_ = false;
  Eigen::Vector3d first_contact_ = Eigen::Vector3d::Zero();
  bool started_ = false;
  RetargetedFrame frame_;
};

/// Per-point segment lengths of a skeleton pose (0 for roots).
std::vector<double> segment_lengths(const Skeleton& skeleton, std::span<const Eigen::Vector3d> points);

}  // namespace msk::fusion
