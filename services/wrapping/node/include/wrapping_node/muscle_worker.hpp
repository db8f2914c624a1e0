#pragma once
// One muscle's deformation on its own thread. The node posts frames into its mailbox
// (runtime::FrameMailbox): live, a frame the worker has not started yet is replaced (and
// counted as dropped), so a slow muscle never delays another one and never falls behind the
// stream; lossless, frames queue in order and posting waits for room.
#include <wrapping_node/fair_slots.hpp>
#include <wrapping_node/latest_surfaces.hpp>

#include <wrapping/deformation.hpp>

#include <geometry/aabb_tree.hpp>
#include <model/patient_model.hpp>
#include <runtime/frame_mailbox.hpp>

#include <array>
#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

namespace msk::wrapping {

/// What a worker needs of one frame.
/// The frame moved on by ±step along one coordinate: its region motions and the muscle's lines.
struct CoordinateVariation {
  std::string coordinate;
  double step = 0;                                  ///< rad (or m)
  std::array<std::vector<model::Pose>, 2> motions;  ///< at +step, at -step
  std::array<std::vector<std::vector<Eigen::Vector3d>>, 2> lines;
};

struct MuscleJob {
  uint64_t frame_index = 0;
  int64_t source_stamp_ns = 0;
  std::vector<model::Pose> motions;                 ///< per model region
  std::vector<std::vector<Eigen::Vector3d>> lines;  ///< the muscle's current lines
  std::vector<CoordinateVariation> variations;      ///< for the surface's derivatives (none: not asked)
};

/// A finished frame of one muscle: the deformation, or the error that stopped it.
struct MuscleResult {
  std::string muscle;
  uint64_t frame_index = 0;
  int64_t source_stamp_ns = 0;
  std::optional<DeformationFrame> frame;
  /// Per job variation: its coordinate and the surface's derivative along it (central
  /// differences of the deformation, m per unit of the coordinate).
  std::vector<std::string> derivative_coordinates;
  std::vector<geometry::VertexMatrix> derivatives;
  std::string error;
};

class MuscleWorker {
 public:
  /// Starts the thread, which first builds (and factorises) the muscle's deformer from its
  /// rest surface and rest lines. `done` is called on the worker thread for every frame.
  /// `slots` bounds how many workers deform at once (shared by the node's workers), so the
  /// muscles leave CPU for the rest of the pipeline on the same host; they take turns.
  /// `keep_out` names what the muscle is pushed out of (options.bone_impenetrability is set
  /// from it); with neighbours, every finished surface is also stored for them.
  /// `queue` 0: live; N: lossless with up to N frames waiting.
  /// Precondition: `slots` is not null; with neighbours, keep_out.surfaces is not null.
  MuscleWorker(std::shared_ptr<const model::PatientModel> model, size_t muscle,
               std::vector<std::vector<Eigen::Vector3d>> rest_lines, DeformationOptions options,
               std::function<void(MuscleResult&&)> done, std::shared_ptr<FairSlots> slots,
               Impenetrability keep_out = {}, size_t queue = 0);
  /// Stops the thread: a worker waiting for a frame or a CPU slot leaves at once, one
  /// deforming finishes that frame first.
  ~MuscleWorker();
  MuscleWorker(const MuscleWorker&) = delete;
  MuscleWorker& operator=(const MuscleWorker&) = delete;

  /// Hands over a frame: live, replacing one not started yet (counted as dropped); lossless,
  /// waiting for room in the queue.
  void post(MuscleJob job);
  uint64_t dropped() const { return mailbox_.dropped(); }
  uint64_t completed() const { return completed_; }
  /// Waits until no frame is waiting or running (for tests and orderly shutdown).
  bool wait_idle(std::chrono::milliseconds timeout);

 private:
  void run(const std::stop_token& stop);
  /// Builds the deformer and the bone trees; a failure is kept in setup_error_.
  void setup();
  /// Waits for a CPU slot, then deforms the next frame (live: the newest posted); nullopt when
  /// stopped first. Precondition: a frame is waiting.
  std::optional<MuscleResult> deform_next(const std::stop_token& stop);
  MuscleResult deform(const MuscleJob& job);
  /// The surface at `motions` and `lines` (the obstacles moved with the bones).
  DeformationFrame surface(const std::vector<model::Pose>& motions,
                           const std::vector<std::vector<Eigen::Vector3d>>& lines) const;

  std::shared_ptr<const model::PatientModel> model_;
  size_t muscle_;
  std::vector<std::vector<Eigen::Vector3d>> rest_lines_;
  DeformationOptions options_;
  std::function<void(MuscleResult&&)> done_;
  std::shared_ptr<FairSlots> slots_;
  Impenetrability keep_out_;
  std::unique_ptr<MuscleDeformer> deformer_;
  std::string setup_error_;
  /// The bones the muscle must not enter: tree, region index, the muscle's rest clearance.
  struct Bone {
    std::unique_ptr<geometry::AabbTree> tree;
    size_t region = 0;
    std::vector<double> clearance;
  };
  std::vector<Bone> bones_;
  size_t origin_ = 0, insertion_ = 0;
  runtime::FrameMailbox<MuscleJob> mailbox_;
  std::atomic<uint64_t> completed_{0};
  std::jthread thread_;  // last: starts once every other member exists
};

}  // namespace msk::wrapping
