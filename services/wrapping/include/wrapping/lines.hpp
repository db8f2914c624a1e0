#pragma once
/// \file Lines of action per frame: each muscle's lines from origin to insertion through its
/// via points and the conditional via points active at the current coordinates, every point
/// moving with its region, each segment wrapped over the line's obstacles (in their current
/// pose). The solver keeps each segment's winding from frame to frame, so a path stays on its
/// side of an obstacle. A muscle that cannot be solved at a frame gets a named error; the
/// others are unaffected.
#include <wrapping/wrap.hpp>

#include <model/patient_model.hpp>

#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace msk::wrapping {

/// One line of action at one frame.
struct LinePath {
  std::string name;
  std::vector<Eigen::Vector3d> points;  ///< lab frame (m), including points on obstacles
  /// Per point, the model region it moves with (an obstacle's region for a point on it).
  std::vector<size_t> point_regions;
  double length = 0;     ///< m
  bool wrapped = false;  ///< an obstacle is touched
  /// Obstacles skipped because a segment endpoint lay inside them (the segment stays straight).
  std::vector<std::string> endpoint_inside;
};

/// One muscle's lines at one frame, or the reason they could not be computed.
struct MuscleLines {
  std::string muscle;
  std::vector<LinePath> lines;
  std::string error;  ///< empty when solved
};

/// The per-frame solver of one model revision.
class LineOfActionSolver {
 public:
  /// \throws std::invalid_argument naming the muscle when a path point or obstacle refers to
  ///   a region that is not in the model, or a line names an obstacle the muscle lacks.
  explicit LineOfActionSolver(const model::PatientModel& model, const WrapOptions& options = {});

  /// Solves every muscle. `region_motions`: one per model region (rest → current), in model
  /// order; `coordinates`: coordinate name → value (rad) for the conditional points (a
  /// conditional point whose coordinate is missing is inactive).
  /// \throws std::invalid_argument when region_motions does not have one pose per region.
  const std::vector<MuscleLines>& solve(const std::vector<model::Pose>& region_motions,
                                        const std::map<std::string, double>& coordinates);

  const std::vector<MuscleLines>& last() const { return out_; }

  /// Solves muscle `m` (index into the model's muscles) alone, as solve() does. Each wrap keeps
  /// the side it wound round at the frame before; with `remember` false the solve leaves that
  /// memory as it was (a look at a nearby pose that must not steer the next frame).
  /// An error is returned in MuscleLines::error. Precondition: m < the model's muscles.
  MuscleLines solve_muscle(size_t m, const std::vector<model::Pose>& motions,
                           const std::map<std::string, double>& coordinates, bool remember = true);

 private:
  const model::PatientModel* model_;
  WrapOptions options_;
  std::map<std::string, size_t> region_;
  /// Winding of each wrapped segment, keyed by muscle, line, segment and obstacle index.
  std::map<std::tuple<size_t, size_t, size_t, size_t>, Eigen::Vector3d> winding_;
  std::vector<MuscleLines> out_;
};

}  // namespace msk::wrapping
