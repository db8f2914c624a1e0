#include <fusion/source/motion_source.hpp>

#include <bus/errors.hpp>

#include <algorithm>
#include <stdexcept>
#include <thread>

namespace msk::fusion::source {
namespace {

io::MarkerTrial checked(io::MarkerTrial trial, const SourceOptions& o) {
  check_shape(trial);
  if (o.subject.empty()) throw std::invalid_argument("motion source: the subject is empty");
  if (!o.fast && o.stream_depth <= 0)
    throw std::invalid_argument("motion source: stream depth " + std::to_string(o.stream_depth) + " is not positive");
  return trial;
}

bus::QosSettings markers_qos(const SourceOptions& o) {
  bus::QosSettings q = bus::qos_for(bus::QosProfile::stream, o.stream_depth);
  if (o.fast) q.history_depth = 0;  // keep-all: a fast writer must not overwrite unacknowledged frames
  return q;
}

// The message changes only with the stream's phase (a status goes out on every change).
runtime::StatusReport report_status(const StreamReport& r, const std::string& what) {
  return {.state = runtime::State::ready, .frames_out = r.frames_sent, .message = what};
}

}  // namespace

MotionSource::MotionSource(const bus::Participant& participant, io::MarkerTrial trial, SourceOptions options)
    : trial_(checked(std::move(trial), options)),
      options_(std::move(options)),
      marker_set_(make_marker_set(trial_, options_.subject, options_.source.empty() ? trial_.source : options_.source)),
      set_writer_(participant, topics::marker_set, bus::QosProfile::model),
      markers_(participant, topics::markers, markers_qos(options_)),
      status_(participant, "source") {
  set_writer_.write(marker_set_);
  status_.update({.message = "'" + marker_set_.subject + "' " + std::to_string(trial_.frame_count()) +
                             " frames, waiting to stream"});
}

bool MotionSource::wait_for_subscribers(size_t n, std::chrono::milliseconds timeout) const {
  return markers_.wait_for_matched(n, timeout);
}

bool MotionSource::wait_for_acknowledgments(std::chrono::milliseconds timeout) {
  const bool frames = markers_.wait_for_acknowledgments(timeout);
  return set_writer_.wait_for_acknowledgments(timeout) && frames;
}

FrameCounts MotionSource::send(int64_t row, uint64_t frame_index) {
  const int64_t stamp = bus::now_ns();
  const FrameCounts counts = fill_marker_frame(trial_, row, options_.subject, frame_index, stamp, scratch_);
  try {
    markers_.write(scratch_, stamp);
  } catch (const bus::BusError& e) {
    throw std::runtime_error("motion source: frame " + std::to_string(frame_index) + " (row " + std::to_string(row) +
                             " of '" + trial_.source + "') on " + topics::markers + ": " + e.what());
  }
  return counts;
}

StreamReport MotionSource::stream(const StreamOptions& o, const std::atomic<bool>* stop) {
  FrameSchedule schedule(trial_.frame_count(), o.schedule);
  frame_offset(0, trial_.frame_rate_hz, o.speed);  // validates rate and speed before anything is sent
  const auto period = frame_offset(1, trial_.frame_rate_hz, o.speed);
  StreamReport report;
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto last_send = start;
  while (auto f = schedule.next()) {
    if (stop && stop->load()) {
      report.stopped = true;
      break;
    }
    if (!options_.fast) {
      const auto deadline = start + frame_offset(f->sequence, trial_.frame_rate_hz, o.speed);
      // Sleep in short steps so a stop request is seen promptly.
      for (auto now = clock::now(); now < deadline; now = clock::now()) {
        if (stop && stop->load()) break;
        std::this_thread::sleep_until(std::min(deadline, now + std::chrono::milliseconds(100)));
      }
      if (stop && stop->load()) {
        report.stopped = true;
        break;
      }
      if (clock::now() - deadline > period) ++report.late_frames;
    }
    const FrameCounts counts = send(f->row, f->frame_index);
    last_send = clock::now();
    if (report.frames_sent == 0) report.first_frame_index = f->frame_index;
    report.last_frame_index = f->frame_index;
    report.loops = f->loop;
    report.gaps += counts.gaps;
    report.sanitised += counts.sanitised;
    ++report.frames_sent;
    status_.update(report_status(report, "streaming"));
  }
  report.elapsed_s = std::chrono::duration<double>(last_send - start).count();
  status_.publish(report_status(report, std::string(report.stopped ? "stopped" : "done") + ": " +
                                            std::to_string(report.frames_sent) + " frames sent, " +
                                            std::to_string(report.loops) + " loops"));
  return report;
}

}  // namespace msk::fusion::source
