#pragma once
// The fusion service on the bus: follows the patient model (model/*, transient-local) and the
// marker set (motion/marker_set), fuses every frame of motion/markers and publishes
// motion/regions and motion/joints; takes retargeting constraints on fusion/retargeting and
// reports on status/services. A model update switches revision between two frames; frames
// that arrive before a model and a marker set are kept (up to a bound) and fused once both
// are there.
#include <fusion/engine.hpp>

#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <bus/topics.hpp>
#include <bus/writer.hpp>
#include <model_bus/model_bus.hpp>
#include <runtime/failover.hpp>
#include <runtime/reader_matches.hpp>
#include <runtime/status.hpp>
#include <wire/types.hpp>

#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace msk::fusion {

/// The topics of the node (bus/topics.hpp).
namespace topics {
using bus::topics::joints;       ///< out
using bus::topics::marker_set;   ///< in
using bus::topics::markers;      ///< in
using bus::topics::regions;      ///< out
using bus::topics::retargeting;  ///< in
using bus::topics::status;       ///< out
}  // namespace topics

/// Settings of the node.
struct FusionNodeOptions {
  std::string model_subject;   ///< patient model to follow (empty: the first announced)
  std::string stream_subject;  ///< marker stream to fuse (empty: any)
  FusionOptions fusion;
  std::optional<io::MarkerTrial> static_trial;  ///< calibration trial, if any
  size_t max_pending_frames = 4096;             ///< frames kept while the model or marker set is missing
  /// Keep-last depth of the frame reader and the writers (a live reader too slow for the
  /// stream loses the oldest frames and counts them; the lossless mode keeps all).
  int32_t stream_depth = 1024;
  runtime::ReplicaOptions replica;  ///< failover group, restart seed
};

/// Counters reported on status.
struct FusionCounters {
  uint64_t frames_in = 0, frames_out = 0, frames_dropped = 0, bad_samples = 0;
  uint32_t model_revision = 0;
  double mean_latency_s = 0;  ///< source stamp → region poses written (frames not held back)
};

class FusionNode {
 public:
  /// Valid once constructed: every endpoint exists, nothing is published yet.
  FusionNode(const bus::Participant& participant, FusionNodeOptions options);

  /// Waits up to `timeout` for a frame, then handles all that arrived (model parts, marker
  /// set, requests, frames). Bad samples are counted and reported; the node keeps running.
  /// Returns the number of frames fused.
  int spin_once(std::chrono::milliseconds timeout);

  const FusionCounters& counters() const { return counters_; }
  const std::string& last_error() const { return last_error_; }
  /// The engine of the current model and marker set, if both have arrived.
  const FusionEngine* engine() const { return engine_.get(); }
  /// Waits until `n` writers of motion/markers are matched (a volatile reader drops what is
  /// sent before it has matched the writer).
  bool wait_for_sources(size_t n, std::chrono::milliseconds timeout) const {
    return frames_.wait_for_matched(n, timeout);
  }
  /// This replica's failover role (not enabled unless options.replica names a group).
  const runtime::FailoverRole& failover() const { return failover_; }
  /// Waits until `n` readers of motion/regions are matched (this writer's side of the match).
  bool wait_for_subscribers(size_t n, std::chrono::milliseconds timeout) const;
  /// Waits until `n` readers of motion/regions are matched and each has told on
  /// status/matches that it has matched this writer in turn (a volatile reader drops frames
  /// written before that); false when that has not happened within `timeout`.
  /// \throws bus::BusError when the reader of status/matches cannot be created.
  bool wait_for_readers_matched(size_t n, std::chrono::milliseconds timeout) const;
  /// Waits up to `timeout` until every matched reader acknowledged every region-pose and
  /// joint-centre frame written, so a finite run that exits next loses none still in flight
  /// to a slower reader (a recorder). False on timeout.
  bool flush(std::chrono::milliseconds timeout);
  /// Calls `observer` after every fused frame (on the thread of spin_once).
  void on_frame(std::function<void(const FusionFrame&, const FusionEngine&)> observer) {
    observer_ = std::move(observer);
  }
  /// The node's status publisher (status/services; the run loop sets it to stopping).
  runtime::StatusPublisher& status() { return status_; }
  /// The status now: starting until a model is followed; ready with a model (a marker set
  /// may follow); degraded when the model and marker set do not go together.
  runtime::StatusReport report() const;

 private:
  void take_model_and_markers();
  void take_requests();
  void rebuild();
  int fuse(const wire::MarkerFrame& frame, bool held);
  void fail(const std::string& what);
  runtime::StatusReport report(runtime::State state, std::string message) const;

  bus::Participant participant_;  ///< shares the caller's; for the start-up handshake
  FusionNodeOptions options_;
  model::ModelAssembler assembler_;
  bus::Reader<wire::MarkerSet> marker_set_reader_;
  bus::Reader<wire::MarkerFrame> frames_;
  bus::Reader<wire::RetargetingRequest> requests_;
  runtime::FailoverRole failover_;
  runtime::RetainingWriter<wire::RegionPoses> regions_;
  runtime::RetainingWriter<wire::JointCentres> joints_;
  runtime::StatusPublisher status_;
  runtime::LastFrameFile frame_file_;
  runtime::FrameGaps gaps_;
  runtime::ResumeGate resume_;  ///< after a restart: output held until the readers are back
  runtime::ReaderMatchReporter matches_;  ///< tells the markers' writers that frames_ has matched them
  uint64_t last_frame_ = 0;
  std::optional<model::PatientModel> model_;
  std::optional<wire::MarkerSet> marker_set_;
  std::unique_ptr<FusionEngine> engine_;
  std::deque<wire::MarkerFrame> pending_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<uint8_t> valid_;
  FusionCounters counters_;
  std::string last_error_;
  std::string retargeting_off_;                  ///< why the engine runs without the retargeting asked for
  std::optional<wire::MarkerErrors> ik_errors_;  ///< the last frame's, with inverse kinematics
  double latency_sum_s_ = 0;
  uint64_t latency_frames_ = 0;
  std::function<void(const FusionFrame&, const FusionEngine&)> observer_;
};

}  // namespace msk::fusion
