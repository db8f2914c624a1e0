#pragma once
// The wrapping service on the bus: follows the patient model (model/*) and the region poses
// (motion/regions); for every frame publishes each muscle's wrapped lines of action
// (muscle/lines) and, from one worker thread per muscle, its deformed surface with
// diagnostics (muscle/mesh). A muscle's error is reported for that muscle and frame; the
// others keep flowing. Status on status/services carries the drop and error counters.
#include <wrapping_node/muscle_worker.hpp>

#include <wrapping/lines.hpp>
#include <wrapping/moment_arms.hpp>

#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <bus/topics.hpp>
#include <bus/writer.hpp>
#include <model_bus/model_bus.hpp>
#include <model/muscle_share.hpp>
#include <runtime/failover.hpp>
#include <runtime/reader_matches.hpp>
#include <runtime/status.hpp>
#include <wire/types.hpp>

#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace msk::wrapping {

/// The topics of the node (bus/topics.hpp).
namespace topics {
using bus::topics::lines;    ///< out
using bus::topics::meshes;   ///< out
using bus::topics::regions;  ///< in
using bus::topics::status;   ///< out (runtime::StatusPublisher)
}  // namespace topics

/// Settings of the node.
struct WrappingNodeOptions {
  std::string model_subject;  ///< patient model to follow (empty: the first announced)
  bool deform = true;         ///< also deform the muscle surfaces
  /// With each deformed surface, its derivative with respect to every coordinate the muscle's
  /// lines cross (muscle/mesh's vertex_derivatives), by central differences of the deformation
  /// at ±derivative_step along the coordinate: two more deformations per coordinate.
  bool surface_derivatives = false;
  double derivative_step = 1e-3;  ///< rad (or m)
  DeformationOptions deformation;
  WrapOptions wrap;
  int32_t stream_depth = 64;
  /// Keep each muscle out of its neighbours' latest deformed surfaces (neighbouring_muscles:
  /// rest surfaces within 3 mm); deformation.bone_impenetrability keeps them out of bones.
  bool muscle_impenetrability = false;
  /// Muscles deformed at the same time; 0: one less than the hardware threads, at least 2
  /// (on a two-core PC one slot cannot keep up with four muscles at 200 Hz while the other
  /// core has time to spare).
  int parallel_muscles = 0;
  /// The muscles this replica publishes lines and surfaces of (the others are another
  /// shard's). Muscle impenetrability avoids only neighbours of the same share.
  model::MuscleShare share;
  runtime::ReplicaOptions replica;  ///< failover group, frame file
};

/// Counters reported on status.
struct WrappingCounters {
  uint64_t frames_in = 0, line_sets_out = 0, meshes_out = 0, meshes_dropped = 0, muscle_errors = 0, bad_samples = 0;
  uint32_t model_revision = 0;
};

class WrappingNode {
 public:
  /// Valid once constructed: every endpoint exists, nothing is published yet.
  WrappingNode(const bus::Participant& participant, WrappingNodeOptions options);
  ~WrappingNode();

  /// Waits up to `timeout` for region poses, then handles all that arrived. Returns the
  /// number of frames whose lines were published.
  int spin_once(std::chrono::milliseconds timeout);
  /// Waits until every muscle worker is idle (all posted frames deformed or dropped).
  bool wait_idle(std::chrono::milliseconds timeout);

  /// The counters (call from the thread that spins the node).
  WrappingCounters counters() const;
  std::string last_error() const;
  bool has_model() const { return model_ != nullptr; }
  /// The model being followed (stable while frames of it are being deformed), or null.
  const std::shared_ptr<const model::PatientModel>& model() const { return model_; }
  /// Calls `observer` (on a worker thread) with every finished muscle frame.
  void on_mesh(std::function<void(const MuscleResult&)> observer) { observer_ = std::move(observer); }
  bool wait_for_sources(size_t n, std::chrono::milliseconds timeout) const {
    return poses_.wait_for_matched(n, timeout);
  }
  /// This replica's failover role (not enabled unless options.replica names a group).
  const runtime::FailoverRole& failover() const { return failover_; }
  /// The node's status publisher (status/services; the run loop sets it to stopping).
  runtime::StatusPublisher& status() { return status_; }
  /// The status now: starting until a model is followed, ready while frames flow.
  runtime::StatusReport report() const { return report(ready_state(), ready_message()); }

 private:
  void rebuild(model::PatientModel model);
  /// Per muscle what it keeps out of, from the options (neighbours found once per revision).
  std::vector<Impenetrability> impenetrability();
  /// The frame moved on along each coordinate the muscle's lines cross, for its surface's
  /// derivatives. \throws std::invalid_argument when the lines cannot be solved there.
  std::vector<CoordinateVariation> variations(size_t muscle, const MuscleLines& lines,
                                              const std::vector<model::Pose>& motions);
  void handle(const wire::RegionPoses& sample);
  void finished(MuscleResult&& r);
  void fail(const std::string& what, bool muscle);
  bool awaiting_source() const;
  runtime::State ready_state() const;
  std::string ready_message() const;
  runtime::StatusReport report(runtime::State state, std::string message) const;

  WrappingNodeOptions options_;
  /// Each muscle worker's mailbox: live, or (a lossless participant) every frame kept in order.
  size_t worker_queue_ = 0;
  model::ModelAssembler assembler_;
  bus::Reader<wire::RegionPoses> poses_;
  runtime::FailoverRole failover_;
  runtime::RetainingWriter<wire::LineOfActionPaths> lines_;
  runtime::RetainingWriter<wire::DeformedMesh> meshes_;
  runtime::StatusPublisher status_;
  runtime::LastFrameFile frame_file_;
  runtime::FrameGaps gaps_;
  runtime::ResumeGate resume_;  ///< after a restart: output held until the readers are back
  runtime::ReaderMatchReporter matches_;  ///< tells the poses' writers that poses_ has matched them
  /// Lossless streams: starting until the poses reader has matched a writer, so a supervisor
  /// starts the source only when no frame can come before this stage listens.
  bool lossless_ = false;
  uint64_t last_frame_ = 0;
  std::shared_ptr<const model::PatientModel> model_;
  std::unique_ptr<LineOfActionSolver> solver_;
  std::unique_ptr<MomentArmSolver> arms_;               ///< of the same revision as solver_
  std::vector<bool> in_share_;                          ///< per model muscle
  std::vector<std::unique_ptr<MuscleWorker>> workers_;  ///< per model muscle; null outside the share
  std::map<std::string, double> coordinates_;
  /// Guards counters, last error and the lines and status writers. Not meshes_: only the
  /// workers write it, and a bus writer serialises its own writes.
  mutable std::mutex mutex_;
  WrappingCounters counters_;
  std::string last_error_;
  bool error_pending_ = false;
  std::function<void(const MuscleResult&)> observer_;
};

}  // namespace msk::wrapping
