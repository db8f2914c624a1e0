#pragma once
// The scaling service on the bus: publishes the scaled patient model (keyed transient-local
// parts, a new revision on every rescale), listens for patient landmarks (scaling/landmarks)
// and rescale requests (scaling/request), and reports on status/services.
#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <bus/topics.hpp>
#include <bus/writer.hpp>
#include <model_bus/model_bus.hpp>
#include <runtime/status.hpp>
#include <scaling/scaling.hpp>
#include <wire/types.hpp>

#include <optional>
#include <string>

namespace msk::scaling {

/// The topics the node uses besides model/* (bus/topics.hpp).
namespace topics {
using bus::topics::landmarks;                                         ///< in
inline constexpr const char* request = bus::topics::scaling_request;  ///< in
using bus::topics::status;                                            ///< out
}  // namespace topics

class ScalingNode {
 public:
  /// Valid once constructed: the endpoints exist, nothing is published yet.
  ScalingNode(const bus::Participant& participant, model::PatientModel atlas, ScalingOptions options);

  /// Scales the atlas to `patient` with `method` (and, when given, the multi-resolution
  /// choice) and publishes the model (revision one more than the last published).
  /// \throws what scale_model throws; the node stays usable.
  const ScalingResult& rescale(const PatientLandmarks& patient, Method method,
                               std::optional<bool> multi_resolution = {});

  /// Acts on what arrived: a patient LandmarkSet for this subject replaces the landmarks
  /// and rescales; a ScalingRequest rescales with its method. A bad sample or a failed
  /// rescale is reported on status (and in last_error()) and the node keeps running.
  /// Returns the number of rescales done.
  int poll();

  /// The newest result, if any rescale succeeded.
  const std::optional<ScalingResult>& last() const { return last_; }
  const std::string& last_error() const { return last_error_; }
  /// The node's status publisher (status/services; the run loop sets it to stopping).
  runtime::StatusPublisher& status() { return status_; }
  /// The status now: starting until the first model is published, then ready.
  runtime::StatusReport report() const;
  /// Waits until `n` model subscribers are matched.
  bool wait_for_subscribers(size_t n, std::chrono::milliseconds timeout) const;

 private:
  runtime::StatusReport report(runtime::State state, std::string message) const;

  model::PatientModel atlas_;
  ScalingOptions options_;
  model::ModelPublisher publisher_;
  bus::Reader<wire::LandmarkSet> landmarks_;
  bus::Reader<wire::ScalingRequest> requests_;
  runtime::StatusPublisher status_;
  std::optional<PatientLandmarks> patient_;
  std::optional<ScalingResult> last_;
  std::string last_error_;
  uint32_t revision_;
  uint64_t bad_samples_ = 0;
};

/// A patient LandmarkSet as patient landmarks (all bony, weight 1).
/// \throws std::invalid_argument naming the sample for non-finite positions.
PatientLandmarks from_wire(const wire::LandmarkSet& set);

}  // namespace msk::scaling
