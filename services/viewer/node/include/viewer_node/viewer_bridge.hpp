#pragma once
// The bridge's bus side: follows the patient model (model/*) and the trial's marker set, takes
// every per-frame topic the browsers show (region poses, joint coordinates, markers, lines of
// action, deformed surfaces, fibres) into the scene, and tells the server when it changed. A
// sample the scene refuses (unknown muscle, arrays that do not fit the model, a stale
// revision) and a model part the assembler rejects are logged and counted; the rest flows.
#include <viewer_node/foxglove_channels.hpp>

#include <viewer/problem_log.hpp>
#include <viewer/scene.hpp>

#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <bus/topics.hpp>
#include <bus/waitset.hpp>
#include <bus/writer.hpp>
#include <model_bus/model_bus.hpp>
#include <runtime/reader_matches.hpp>
#include <runtime/status.hpp>
#include <wire/types.hpp>

#include <chrono>
#include <functional>
#include <string>

namespace msk::viewer {

/// The topics of the bridge (bus/topics.hpp): all in but status.
namespace topics {
using bus::topics::fibres;
using bus::topics::joints;
using bus::topics::lines;
using bus::topics::marker_set;
using bus::topics::markers;
using bus::topics::meshes;
using bus::topics::regions;
using bus::topics::status;
}  // namespace topics

/// Settings of the bus side. Built with designated initialisers.
struct ViewerBridgeOptions {
  std::string model_subject;  ///< patient model to follow (empty: the first announced)
  /// Keep-last depth of the per-frame readers: the browsers show the newest state, so a
  /// short history is enough and a slow bridge never piles samples up.
  int32_t stream_depth = 4;
};

/// Counters of the bus side.
struct ViewerBridgeCounters {
  uint64_t samples_in = 0;        ///< per-frame samples taken
  uint64_t refused = 0;           ///< of those, refused by the scene
  uint64_t rejected_parts = 0;    ///< model parts the assembler rejected
  double mean_bus_latency_s = 0;  ///< source stamp to the bridge taking the sample
};

class ViewerBridge {
 public:
  /// Valid once constructed: every reader exists. `scene` and `problems` must outlive it.
  /// \throws bus::BusError from the endpoints.
  ViewerBridge(const bus::Participant& participant, Scene& scene, ProblemLog& problems,
               ViewerBridgeOptions options = {});
  ViewerBridge(const ViewerBridge&) = delete;
  ViewerBridge& operator=(const ViewerBridge&) = delete;

  /// Calls `observer` (on the spinning thread) after samples changed the scene. Set it
  /// before the first spin.
  void on_change(std::function<void()> observer) { on_change_ = std::move(observer); }
  /// Also hands every sample (and each new model's parts) to `channels`, which must outlive
  /// the bridge. Set it before the first spin.
  void feed(FoxgloveChannels& channels) { foxglove_ = &channels; }
  /// Waits up to `timeout` for samples, takes a complete new model revision and every
  /// sample waiting into the scene, and publishes status every second. Returns the number
  /// of samples taken.
  int spin_once(std::chrono::milliseconds timeout);
  /// Waits until the scene has a model; false on timeout (spins meanwhile).
  bool wait_for_model(std::chrono::milliseconds timeout);
  ViewerBridgeCounters counters() const { return counters_; }
  /// The bridge's status publisher (status/services; the run loop sets it to stopping).
  runtime::StatusPublisher& status() { return status_; }
  /// The status now: ready (serving) from the start; bad input is counted, not a fault.
  runtime::StatusReport report() const;

 private:
  template <class T>
  int drain(bus::Reader<T>& reader);
  template <class T>
  void to_foxglove(const char* topic, const T& sample, const std::string& key, bool always = false);
  void model_to_foxglove(const model::PatientModel& m);
  void take_model();
  void report_status();

  Scene& scene_;
  ProblemLog& problems_;
  ViewerBridgeOptions options_;
  model::ModelAssembler assembler_;
  bus::Reader<msk::wire::MarkerSet> marker_set_;
  bus::Reader<msk::wire::MarkerFrame> markers_;
  bus::Reader<msk::wire::RegionPoses> regions_;
  bus::Reader<msk::wire::JointCentres> joints_;
  bus::Reader<msk::wire::LineOfActionPaths> lines_;
  bus::Reader<msk::wire::DeformedMesh> meshes_;
  bus::Reader<msk::wire::FibreSet> fibres_;
  runtime::StatusPublisher status_;
  runtime::ReaderMatchReporter matches_;  ///< tells the frame streams' writers that the readers matched them
  bus::WaitSet waitset_;
  std::function<void()> on_change_;
  FoxgloveChannels* foxglove_ = nullptr;
  ViewerBridgeCounters counters_;
  double latency_sum_s_ = 0;
  size_t rejected_seen_ = 0;
};

}  // namespace msk::viewer
