#pragma once
// One muscle's fibres on its own thread: the thread first decomposes the muscle (once per model
// revision, since a worker lives for one revision), then evaluates the frames the node posts
// into its mailbox (runtime::FrameMailbox): live, a frame the worker has not started yet is
// replaced by a newer one (counted as dropped), so a slow muscle never delays another and never
// queues up; lossless, frames queue in order and posting waits for room.
#include <fibres_node/muscle_decomposition.hpp>

#include <model/patient_model.hpp>
#include <runtime/frame_mailbox.hpp>
#include <wire/types.hpp>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

namespace msk::fibres {

/// What a worker needs of one frame (one of the two inputs, by the node's mode).
struct FibreJob {
  msk::wire::FrameHeader header;     ///< the input sample's header, carried to the output
  std::vector<float> vertices;       ///< embedded: the deformed surface, x y z per vertex (m)
  std::vector<model::Pose> motions;  ///< kinematic: one motion per model region
  /// embedded, when the surface came with them: its derivatives along these coordinates
  /// (muscle/mesh's vertex_derivatives), for the fibres' moment arms.
  std::vector<std::string> derivative_coordinates;
  std::vector<float> vertex_derivatives;
  /// kinematic: the frame moved on by ±step along each coordinate the muscle crosses, for the
  /// fibres' moment arms by central differences of the blend.
  struct Variation {
    std::string coordinate;
    double step = 0;
    std::array<std::vector<model::Pose>, 2> motions;  ///< at +step, at -step
  };
  std::vector<Variation> variations;
};

/// A finished frame of one muscle: its fibres, or the error that stopped it. The pointers are
/// valid during the callback only.
struct FibreResult {
  std::string subject, muscle;
  msk::wire::FrameHeader header;
  const FibreFrame* frame = nullptr;                   ///< null on error
  const MuscleDecomposition* decomposition = nullptr;  ///< null when the decomposition failed
  /// Each fibre's moment arm about each of these coordinates (fibre by fibre), when the job
  /// had the surface's derivatives; valid during the callback only.
  const std::vector<std::string>* moment_arm_coordinates = nullptr;
  const std::vector<float>* moment_arms = nullptr;
  std::string error;  ///< empty on success
};

class FibreWorker {
 public:
  using Done = std::function<void(const FibreResult&)>;

  /// Starts the thread, which decomposes muscle `muscle` of `model` first (from the basis
  /// `bases` kept for its surface and areas when there is one, else storing the one it builds
  /// there; null: no reuse); a decomposition failure is kept and reported with every frame
  /// posted. `done` is called on the worker thread for every frame. `queue` 0: live; N:
  /// lossless with up to N frames waiting. Precondition: muscle < model->muscles.size(), model
  /// not null.
  FibreWorker(std::shared_ptr<const model::PatientModel> model, size_t muscle, FibresNodeOptions options, Done done,
              size_t queue = 0, std::shared_ptr<BasisCache> bases = nullptr);
  /// Stops the thread (see stop()).
  ~FibreWorker();
  FibreWorker(const FibreWorker&) = delete;
  FibreWorker& operator=(const FibreWorker&) = delete;

  /// Stops the thread and waits for it: a worker waiting for a frame leaves at once, one
  /// decomposing or evaluating finishes that first; a frame still posted is left undone.
  /// Idempotent; frames posted afterwards are never evaluated.
  void stop();
  /// Hands over a frame: live, replacing one not started yet (counted as dropped); lossless,
  /// waiting for room in the queue.
  void post(FibreJob job);
  /// Frames replaced before they were started (live).
  uint64_t dropped() const { return mailbox_.dropped(); }
  /// The muscle's index in the model.
  size_t muscle() const { return muscle_; }
  /// Frames finished (fibres or error).
  uint64_t completed() const { return completed_; }
  /// Waits until the decomposition is over and no frame is waiting or running.
  bool wait_idle(std::chrono::milliseconds timeout);
  /// The decomposition once it succeeded; null while it runs or when it failed.
  std::shared_ptr<const MuscleDecomposition> decomposition() const;
  /// Why the decomposition failed (empty while it runs or when it succeeded).
  std::string decomposition_error() const;

 private:
  void run(const std::stop_token& stop);
  /// Decomposes the muscle; keeps the result or the error.
  void decompose();
  /// Evaluates one frame and hands the result to `done_`.
  void evaluate(const FibreJob& job);
  /// Kinematic mode: the fibres' moment arms about the job's variations, from frame_'s lengths'
  /// neighbours (central differences of the blend), into coordinates_ and moment_arms_.
  void kinematic_moment_arms(const FibreJob& job);

  std::shared_ptr<const model::PatientModel> model_;
  size_t muscle_;
  FibresNodeOptions options_;
  Done done_;
  std::shared_ptr<BasisCache> bases_;
  std::shared_ptr<MuscleDecomposition> decomposition_;  ///< written once by the thread, under mutex_
  std::string error_;                                   ///< the decomposition's failure, under mutex_
  FibreFrame frame_;                                    ///< the thread's output buffer (allocated once)
  FibreFrame moved_;                                    ///< the fibres at a frame moved along a coordinate
  std::vector<std::string> coordinates_;                ///< of the moment arms being published
  std::vector<float> moment_arms_;                      ///< of the frame being published
  mutable std::mutex mutex_;
  std::condition_variable ready_changed_;
  bool ready_ = false;  ///< the decomposition is over (succeeded or failed)
  runtime::FrameMailbox<FibreJob> mailbox_;
  std::atomic<uint64_t> completed_{0};
  std::jthread thread_;  // last: starts once every other member exists
};

}  // namespace msk::fibres
