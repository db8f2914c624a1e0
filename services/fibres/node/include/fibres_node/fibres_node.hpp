#pragma once
// The fibres service on the bus: follows the patient model (model/*), decomposes each muscle
// once per model revision (on the muscle's own worker thread, off the bus threads; a muscle
// whose rest surface and areas a new revision left as they were reuses its kept harmonic
// field, tracer and signed distance, so only its contours and mapping are redone), and for
// every input frame publishes each muscle's fibres on muscle/fibres: in the embedded mode from
// the deformed surfaces on muscle/mesh (as the wrapping service publishes them), in the
// kinematic mode from the region poses on motion/regions. A bad sample is reported by name
// (status/services and last_error) and the next frames flow; status carries the counters.
#include <fibres_node/fibre_series_writer.hpp>
#include <fibres_node/fibre_worker.hpp>

#include <wrapping/moment_arms.hpp>
#include <fibres_node/fibres_options.hpp>

#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <bus/topics.hpp>
#include <bus/writer.hpp>
#include <model_bus/model_bus.hpp>
#include <runtime/reader_matches.hpp>
#include <runtime/status.hpp>
#include <wire/types.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace msk::fibres {

/// The topics of the node (bus/topics.hpp).
namespace topics {
using bus::topics::fibres;   ///< out
using bus::topics::meshes;   ///< in, embedded mode
using bus::topics::regions;  ///< in, kinematic mode
using bus::topics::status;   ///< out
}  // namespace topics

/// Counters reported on status.
struct FibresCounters {
  uint64_t frames_in = 0;       ///< input samples taken (meshes, or region frames)
  uint64_t fibre_sets_out = 0;  ///< muscle/fibres samples written
  uint64_t dropped = 0;         ///< frames a newer one replaced before they were evaluated
  uint64_t decompositions = 0;  ///< muscles decomposed (every revision followed)
  /// Of them, decomposed from the basis kept for an unchanged rest surface and areas.
  uint64_t bases_reused = 0;
  uint64_t muscle_errors = 0;   ///< frames a muscle could not evaluate (or not decompose)
  uint64_t bad_samples = 0;     ///< input samples refused before evaluation
  double mean_latency_s = 0;    ///< source stamp to fibre set written, over the sets written
  uint32_t model_revision = 0;
};

class FibresNode {
 public:
  /// Valid once constructed: every endpoint exists (the input reader of the mode only),
  /// nothing is published yet. \throws bus::BusError from the endpoints.
  FibresNode(const bus::Participant& participant, FibresNodeOptions options);
  /// Stops the workers (a muscle still decomposing finishes first).
  ~FibresNode();
  FibresNode(const FibresNode&) = delete;
  FibresNode& operator=(const FibresNode&) = delete;

  /// Takes a new model revision if one is complete, waits up to `timeout` for input samples,
  /// then hands every sample that arrived to its muscles' workers, and publishes status (at
  /// once after an error, else every second). Returns the number of samples handled.
  int spin_once(std::chrono::milliseconds timeout);
  /// Waits until every muscle is decomposed and its worker idle (all posted frames finished
  /// or dropped); false on timeout.
  bool wait_idle(std::chrono::milliseconds timeout);

  /// The counters (any thread).
  FibresCounters counters() const;
  /// The newest error message (any thread); empty when none.
  std::string last_error() const;
  /// True once a complete model is followed (call from the spinning thread).
  bool has_model() const { return model_ != nullptr; }
  /// The model being followed, or null (call from the spinning thread).
  const std::shared_ptr<const model::PatientModel>& model() const { return model_; }
  /// The decomposition of `muscle` in the model followed: null while it runs, when it failed
  /// or for an unknown muscle (call from the spinning thread).
  std::shared_ptr<const MuscleDecomposition> decomposition(const std::string& muscle) const;
  /// Calls `observer` on a worker thread with every finished muscle frame (before it is
  /// published). Set it before the first spin.
  void on_fibres(std::function<void(const FibreResult&)> observer) { observer_ = std::move(observer); }
  /// Waits until `n` writers of the mode's input topic are matched.
  bool wait_for_sources(size_t n, std::chrono::milliseconds timeout) const;
  /// With options.vtp_dir: writes every muscle's .pvd of the frames written so far and returns
  /// their paths (empty without vtp_dir). Call after wait_idle() for a complete series.
  /// \throws io::IoError when one cannot be written.
  std::vector<std::filesystem::path> finish_series() const;
  /// This replica's failover role (not enabled unless options.replica names a group).
  const runtime::FailoverRole& failover() const { return failover_; }
  /// The node's status publisher (status/services; the run loop sets it to stopping).
  runtime::StatusPublisher& status() { return status_; }
  /// The status now: starting until every muscle of the model followed is decomposed, then
  /// ready (call from the spinning thread).
  runtime::StatusReport report() const;

 private:
  void rebuild(model::PatientModel model);
  /// The muscle's worker, or null: silently for another share's muscle, after reporting it
  /// for a muscle the model does not have.
  FibreWorker* worker_for(const std::string& muscle, const std::string& sample);
  /// False (after reporting it) when the header is for another revision than the model's.
  bool same_revision(const msk::wire::FrameHeader& header, const std::string& sample);
  void handle(msk::wire::DeformedMesh&& sample);
  /// Kinematic mode: the frame `motions` moved on along each coordinate muscle `muscle` crosses.
  std::vector<FibreJob::Variation> variations(size_t muscle, const std::vector<model::Pose>& motions) const;
  void handle(const msk::wire::RegionPoses& sample);
  template <class T>
  int drain(std::optional<bus::Reader<T>>& reader, std::chrono::milliseconds timeout);
  /// On a worker thread: the observer, then the fibre set published, then the series.
  void finished(const FibreResult& r);
  /// Writes the result's fibre set and counts it. Precondition: r.frame is set.
  void publish(const FibreResult& r);
  void fail(const std::string& what, bool muscle);
  void report_status();
  runtime::StatusReport report(runtime::State state, std::string message) const;

  FibresNodeOptions options_;
  /// Each worker's mailbox: live, or (a lossless participant) every frame kept in order.
  size_t worker_queue_ = 0;
  model::ModelAssembler assembler_;
  std::optional<bus::Reader<msk::wire::DeformedMesh>> meshes_;
  std::optional<bus::Reader<msk::wire::RegionPoses>> poses_;
  runtime::FailoverRole failover_;
  runtime::RetainingWriter<msk::wire::FibreSet> fibres_;
  runtime::StatusPublisher status_;
  runtime::LastFrameFile frame_file_;
  runtime::FrameGaps gaps_;
  runtime::ResumeGate resume_;           ///< after a restart: output held until the readers are back
  runtime::ReaderMatchReporter matches_;  ///< tells the input's writers that its reader has matched them
  /// Lossless streams: starting until the input reader has matched a writer, so a supervisor
  /// starts the source only when no frame can come before this stage listens.
  bool lossless_ = false;
  std::atomic<uint64_t> last_frame_{0};  ///< newest frame index of a fibre set written (workers)
  std::optional<FibreSeriesWriter> series_;
  std::shared_ptr<const model::PatientModel> model_;
  /// Kinematic mode: the coordinates the fibres' moment arms are about, and the last frame's
  /// values (null when the model's joints cannot give them).
  std::unique_ptr<wrapping::MomentArmSolver> arms_;
  std::map<std::string, double> coordinates_;
  /// The share's muscles' bases, kept across revisions (the workers look up and store).
  std::shared_ptr<BasisCache> bases_ = std::make_shared<BasisCache>();
  std::vector<std::unique_ptr<FibreWorker>> workers_;  ///< one per muscle of the share, model order
  std::map<std::string, size_t> muscle_index_;         ///< the share's muscles' workers
  std::set<std::string> other_shares_;                 ///< the model's muscles outside the share
  /// Guards the counters and the last error. Not fibres_: the workers
  /// write it, and a bus writer serialises its own writes.
  mutable std::mutex mutex_;
  FibresCounters counters_;
  uint64_t retired_decompositions_ = 0, retired_dropped_ = 0;  ///< of the workers of earlier revisions
  double latency_sum_s_ = 0;
  std::string last_error_;
  bool error_pending_ = false;
  std::function<void(const FibreResult&)> observer_;
};

}  // namespace msk::fibres
