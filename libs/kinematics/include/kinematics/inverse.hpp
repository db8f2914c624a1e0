#pragma once
/// \file Inverse kinematics as OpenSim defines it: per frame, the coordinates q minimising
/// Σ wᵢ ‖xᵢ − x̂ᵢ(q)‖² over the observed markers plus Σ w_c (q_c − v_c)² over the coordinate
/// tasks; locked coordinates held at their defaults, clamped ones kept within their ranges,
/// coupled ones following their couplers (exactly, or weighted as the constraint weight says);
/// a marker without an observation drops out of the sum. Levenberg–Marquardt on the analytic
/// Jacobians (kinematics/forward.hpp), warm-started from the previous frame.
#include <kinematics/forward.hpp>
#include <kinematics/multibody.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace msk::kinematics {

struct MarkerTask {
  int marker = -1;  ///< index into Multibody::markers()
  double weight = 1;
};

struct CoordinateTask {
  int coordinate = -1;  ///< index into Multibody::coordinates()
  double weight = 1;
  double value = 0;  ///< rad or m
};

struct InverseKinematicsOptions {
  /// Convergence: the largest component of the cost's gradient over the free coordinates
  /// (m² per rad or per m) below this, and the last step shorter than this (rad or m).
  double accuracy = 1e-5;
  int max_iterations = 100;
  /// OpenSim's constraint_weight: infinity (or not positive, as an unassigned one) enforces
  /// the model's coordinate couplers exactly (each coupled coordinate follows its independent
  /// one and is not free); a finite weight w adds w (q_dependent − s·f(q_independent))² per
  /// coupler to the cost instead.
  double constraint_weight = std::numeric_limits<double>::infinity();
};

/// One frame's solution and what OpenSim reports of it.
struct InverseKinematicsFrame {
  Eigen::VectorXd q;                  ///< every coordinate (rad, m)
  std::vector<double> marker_errors;  ///< ‖xᵢ − x̂ᵢ(q)‖ per marker task (m); NaN when it dropped out
  double total_squared_error = 0;     ///< Σ ‖xᵢ − x̂ᵢ‖² over the markers used, unweighted (m²)
  double rms = 0;                     ///< √(total / markers used) (m)
  double max = 0;                     ///< largest marker error (m)
  int max_marker = -1;                ///< the marker task with the largest error; -1 when none was used
  double cost = 0;                    ///< the weighted objective at q
  double gradient = 0;                ///< largest component of its gradient over the free coordinates
  int markers_used = 0;
  int iterations = 0;
  bool converged = false;  ///< the gradient and the step fell below the accuracy within max_iterations
};

class InverseKinematics {
 public:
  /// \throws KinematicsError for a task naming no marker or coordinate of `multibody`, or a
  /// negative weight. `multibody` must outlive the solver.
  InverseKinematics(const Multibody& multibody, std::vector<MarkerTask> markers,
                    std::vector<CoordinateTask> coordinates, InverseKinematicsOptions options = {});

  /// Solves one frame: `observed[i]` is marker task i's position (m, ground frame), used when
  /// valid[i] is non-zero and the position finite. Starts from the previous solution (the
  /// defaults at first, or set_start's q). \pre both spans have one entry per marker task.
  const InverseKinematicsFrame& solve(std::span<const Eigen::Vector3d> observed, std::span<const uint8_t> valid);
  /// The next solve starts from `q` (every coordinate).
  void set_start(const Eigen::VectorXd& q);
  /// Coordinate task `task`'s target from now on (rad or m; a from_file task's per frame).
  /// \pre task < the number of coordinate tasks.
  void set_coordinate_value(size_t task, double value) { coordinates_[task].value = value; }
  /// The objective at `q` for these observations (what solve minimises).
  double cost(const Eigen::VectorXd& q, std::span<const Eigen::Vector3d> observed,
              std::span<const uint8_t> valid) const;

  const std::vector<MarkerTask>& marker_tasks() const noexcept { return markers_; }
  /// The model solved on.
  const Multibody& multibody() const noexcept { return multibody_; }
  const std::vector<int>& free_coordinates() const noexcept { return free_; }

 private:
  /// Residuals r (weighted) and, when `jacobian` is given, dr/dq over the free coordinates.
  void residuals(const Eigen::VectorXd& q, std::span<const Eigen::Vector3d> observed, std::span<const uint8_t> valid,
                 Eigen::VectorXd& r, Eigen::MatrixXd* jacobian) const;
  void keep_within_ranges(Eigen::VectorXd& q) const;

  const Multibody& multibody_;
  std::vector<MarkerTask> markers_;
  std::vector<CoordinateTask> coordinates_;
  InverseKinematicsOptions options_;
  bool strict_couplings() const noexcept;

  std::vector<int> free_;        // coordinates neither locked nor (strictly) coupled
  std::vector<int> free_index_;  // per coordinate: its index in free_, -1: not free
  Eigen::VectorXd start_;
  InverseKinematicsFrame frame_;
  mutable MultibodyPose pose_;
  mutable Eigen::Matrix<double, 3, Eigen::Dynamic> point_jacobian_;
};

}  // namespace msk::kinematics
