#pragma once
/// \file Moment arms of lines of action as OpenSim defines them (its MuscleAnalysis; Sherman,
/// Seth and Delp 2013): r = −∂l/∂q, for each coordinate q of the model's joints between two
/// regions. Differentiated through the model's kinematics, analytically: a wrapped path is
/// stationary in its tangent points (they slide without changing its length to first order),
/// so ∂l/∂q = Σ over the path's straight pieces û · (v_end − v_start), each end moving with its
/// region (a point on an obstacle with the obstacle's region) at v = ω × (x − c) when the
/// region is below the coordinate's joint (ω the coordinate's current axis, c the joint's
/// current centre) and 0 otherwise. A conditional point switching on or off is a step the
/// derivative does not see, as in OpenSim.
#include <wrapping/lines.hpp>

#include <model/patient_model.hpp>

#include <Eigen/Geometry>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace msk::wrapping {

class MomentArmSolver {
 public:
  /// Prepares, per coordinate of every joint between two regions, the regions it moves.
  /// \throws std::invalid_argument naming the joint when it names a region the model lacks.
  explicit MomentArmSolver(const model::PatientModel& model);

  /// The coordinates moment arms are given for, in the model's joint and coordinate order.
  const std::vector<std::string>& coordinates() const noexcept { return names_; }

  /// Per coordinate (coordinates() order), whether `path` crosses its joint: some of its points
  /// move with it and some do not. \pre path.point_regions has one region per point.
  std::vector<bool> crossed(const LinePath& path) const;

  /// Per coordinate (coordinates() order), the moment arm (m) of `path` at the frame it was
  /// solved for: `region_motions` (one per model region) and `coordinates` (rad by name; a
  /// coordinate missing takes its rest value). 0 for a coordinate the path does not cross.
  /// \pre the path came from a LineOfActionSolver of the same model at those motions.
  std::vector<double> moment_arms(const LinePath& path, const std::vector<model::Pose>& region_motions,
                                  const std::map<std::string, double>& coordinates) const;
  /// Moves the frame (`region_motions`, one per model region, and `coordinates`, rad by name)
  /// on by `h` (rad) along coordinate `a` (coordinates() order): every region below its joint
  /// turned by h about the coordinate's current axis through the joint's current centre, and
  /// coordinates[its name] += h. To first order in h this is the motion moment_arms
  /// differentiates along, so quantities at ±h give the same derivative by central differences
  /// (for what moment_arms cannot differentiate in closed form, a deformed surface).
  /// \pre a < coordinates().size(); region_motions has one motion per model region.
  void advance(size_t a, double h, std::vector<model::Pose>& region_motions,
               std::map<std::string, double>& coordinates) const;

  /// The same with crossed(path) already at hand.
  std::vector<double> moment_arms(const LinePath& path, const std::vector<model::Pose>& region_motions,
                                  const std::map<std::string, double>& coordinates,
                                  const std::vector<bool>& crossed) const;

 private:
  /// Coordinate a's axis and centre at the frame, in the model frame.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> axis_at(size_t a, const std::vector<model::Pose>& motions,
                                                      const std::map<std::string, double>& coordinates) const;

  struct Axis {
    size_t joint = 0, index = 0;  // the joint and the coordinate's place in it
    size_t parent = 0;            // the joint's parent region
    std::vector<bool> moves;      // per region: below the joint
  };
  const model::PatientModel* model_;
  std::vector<std::string> names_;
  std::vector<Axis> axes_;
};

}  // namespace msk::wrapping
