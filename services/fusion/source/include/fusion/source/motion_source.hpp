#pragma once
/// \file The motion source on the bus: streams a marker trial as live motion. The marker set
/// goes once on motion/marker_set (model QoS: reliable, transient-local, so late joiners get
/// it), then one MarkerFrame per mocap frame on motion/markers (stream QoS), paced in real
/// time (or a multiple of it) by absolute deadlines, or as fast as the readers take them.
#include <fusion/source/frames.hpp>
#include <fusion/source/schedule.hpp>

#include <bus/participant.hpp>
#include <bus/topics.hpp>
#include <bus/writer.hpp>
#include <io/marker_trial.hpp>
#include <runtime/status.hpp>
#include <wire/types.hpp>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>

namespace msk::fusion::source {

/// The topics of the motion source (bus/topics.hpp).
namespace topics {
using bus::topics::marker_set;  ///< out, model QoS
using bus::topics::markers;     ///< out, stream QoS
}  // namespace topics

/// How the source publishes.
struct SourceOptions {
  std::string subject = "phantom";  ///< key of every sample; fusion matches it against the model's subject
  std::string source;               ///< MarkerSet.source; empty: the trial's source
  /// As fast as possible: no sleeping, and the markers writer keeps all unacknowledged frames
  /// (reliable keep-all) so a reliable reader loses none; a write then blocks while a reader
  /// lags (and fails with bus::VendorError when it lags by more than the vendor's blocking time).
  bool fast = false;
  int32_t stream_depth = 8;  ///< keep-last depth of the markers writer when not fast
};

/// How one stream runs.
struct StreamOptions {
  ScheduleOptions schedule;
  double speed = 1.0;  ///< multiple of the trial's rate: 1 real time, 2 twice as fast (ignored when fast)
};

/// What a stream did.
struct StreamReport {
  uint64_t frames_sent = 0;
  uint64_t loops = 0;        ///< passes over the range begun after the first
  uint64_t gaps = 0;         ///< invalid markers sent, over all frames
  uint64_t sanitised = 0;    ///< of those, markers flagged valid with non-finite coordinates
  uint64_t late_frames = 0;  ///< frames sent more than one frame period after their deadline
  uint64_t first_frame_index = 0;
  uint64_t last_frame_index = 0;
  double elapsed_s = 0;  ///< stream start (first deadline) to the last send
  bool stopped = false;  ///< the stop flag ended the stream early
};

/// Streams one trial. Valid once constructed: both writers exist and the marker set has been
/// published.
class MotionSource {
 public:
  /// \throws std::invalid_argument when the trial fails check_shape or the subject is empty;
  ///   bus errors (VendorError, TypeMismatchError, SampleError for a too-long subject).
  MotionSource(const bus::Participant& participant, io::MarkerTrial trial, SourceOptions options);

  /// Waits until at least `n` readers are matched on motion/markers; false on timeout.
  bool wait_for_subscribers(size_t n, std::chrono::milliseconds timeout) const;
  /// Waits until every matched reader acknowledged everything both writers wrote (the
  /// marker set and every frame); false on timeout. \throws bus::VendorError.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout);
  /// Readers matched on motion/markers now.
  size_t subscribers() const { return markers_.matched(); }

  /// Sends row `row` as frame `frame_index`, stamped with the system clock now (ns since the
  /// Unix epoch). \throws std::out_of_range on a bad row; std::runtime_error naming the frame
  /// when the bus refuses the sample.
  FrameCounts send(int64_t row, uint64_t frame_index);

  /// Streams the rows `options.schedule` selects, frame k due at start + frame_offset(k):
  /// sleeps until each deadline (none when fast). Returns when the schedule is done or
  /// `stop` (when given) becomes true; an endless loop needs `stop`.
  /// \throws std::invalid_argument (bad schedule or speed); what send throws.
  StreamReport stream(const StreamOptions& options, const std::atomic<bool>* stop = nullptr);

  const wire::MarkerSet& marker_set() const noexcept { return marker_set_; }
  const io::MarkerTrial& trial() const noexcept { return trial_; }
  const SourceOptions& options() const noexcept { return options_; }
  /// The source's status publisher (status/services, service "source"): starting until the
  /// stream begins, ready while it runs (frames_out: frames sent), stopping once stop() is
  /// called on it.
  runtime::StatusPublisher& status() noexcept { return status_; }

 private:
  io::MarkerTrial trial_;
  SourceOptions options_;
  wire::MarkerSet marker_set_;
  bus::Writer<wire::MarkerSet> set_writer_;
  bus::Writer<wire::MarkerFrame> markers_;
  wire::MarkerFrame scratch_;
  runtime::StatusPublisher status_;
};

}  // namespace msk::fusion::source
