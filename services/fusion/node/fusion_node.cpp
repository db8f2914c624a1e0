#include <fusion_node/fusion_node.hpp>

#include <runtime/drain.hpp>

#include "fusion_wire.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <utility>

namespace msk::fusion {

FusionNode::FusionNode(const bus::Participant& participant, FusionNodeOptions options)
    : participant_(participant),
      options_(std::move(options)),
      assembler_(participant, options_.model_subject),
      marker_set_reader_(participant, topics::marker_set, bus::QosProfile::model),
      frames_(participant, topics::markers, bus::QosProfile::stream, options_.stream_depth),
      requests_(participant, topics::retargeting, bus::QosProfile::stream),
      failover_(participant, options_.replica.failover),
      regions_(participant, topics::regions, bus::qos_for(bus::QosProfile::stream, options_.stream_depth),
               failover_.retain(), [](const wire::RegionPoses& s) { return s.subject; }),
      joints_(participant, topics::joints, bus::qos_for(bus::QosProfile::stream, options_.stream_depth),
              failover_.retain(), [](const wire::JointCentres& s) { return s.subject; }),
      status_(participant, "fusion"),
      frame_file_(options_.replica.frame_file(status_.service())),
      gaps_(frame_file_.previous()),
      resume_(frame_file_.previous_readers()),
      matches_(participant, status_.service()) {
  matches_.watch(frames_);
}

bool FusionNode::wait_for_subscribers(size_t n, std::chrono::milliseconds timeout) const {
  return regions_.writer().wait_for_matched(n, timeout);
}

bool FusionNode::wait_for_readers_matched(size_t n, std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  if (!regions_.writer().wait_for_matched(n, timeout)) return false;
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
  return runtime::wait_for_readers_matched(participant_, topics::regions, regions_.writer().guid(), n,
                                           std::max(left, std::chrono::milliseconds(0))) >= n;
}

bool FusionNode::flush(std::chrono::milliseconds timeout) {
  const bool regions = regions_.writer().wait_for_acknowledgments(timeout);
  return joints_.writer().wait_for_acknowledgments(timeout) && regions;
}

void FusionNode::fail(const std::string& what) {
  ++counters_.bad_samples;
  last_error_ = what;
  status_.update(report(runtime::State::degraded, what));
}

void FusionNode::rebuild() {
  engine_.reset();
  if (!model_ || !marker_set_) return;
  const std::string what = "model '" + model_->subject + "' revision " + std::to_string(model_->revision) +
                           " with marker set of '" + marker_set_->subject + "': ";
  const io::MarkerTrial* st = options_.static_trial ? &*options_.static_trial : nullptr;
  const auto build = [&](const FusionOptions& o) {
    engine_ = std::make_unique<FusionEngine>(*model_, marker_set_->names, marker_set_->frame_rate_hz, o, st);
    counters_.model_revision = model_->revision;
  };
  retargeting_off_.clear();
  try {
    build(options_.fusion);
  } catch (const std::exception& e) {
    if (!options_.fusion.retarget) return fail(what + e.what());
    // A model retargeting cannot use still gets everything else: said on status, not silent.
    FusionOptions without = options_.fusion;
    without.retarget = false;
    try {
      build(without);
      retargeting_off_ = "retargeting is off: " + std::string(e.what());
      fail(what + retargeting_off_);
      return;
    } catch (const std::exception& again) {
      return fail(what + again.what());
    }
  }
  status_.update(report());
}

void FusionNode::take_model_and_markers() {
  bool changed = false;
  if (auto m = assembler_.poll()) {
    model_ = std::move(*m);
    changed = true;
  }
  while (auto s = marker_set_reader_.try_take()) {
    if (!options_.stream_subject.empty() && s->data.subject != options_.stream_subject) continue;
    marker_set_ = std::move(s->data);
    changed = true;
  }
  if (changed) rebuild();
}

void FusionNode::take_requests() {
  while (auto r = requests_.try_take()) {
    const auto& q = r->data;
    if (model_ && q.subject != model_->subject) continue;
    const std::string what = std::string(topics::retargeting) + " request " + std::to_string(q.request_id);
    try {
      if (q.enabled != options_.fusion.retarget) {
        options_.fusion.retarget = q.enabled;
        rebuild();
      }
      if (q.enabled && engine_) engine_->set_retargeting(q.step_length_scale, q.keep_foot_contacts, q.segment_lengths);
      status_.update(report(runtime::State::ready, what + " applied"));
    } catch (const std::exception& e) {
      fail(what + ": " + e.what());
    }
  }
}

int FusionNode::fuse(const wire::MarkerFrame& frame, bool held) {
  size_t non_finite = 0;
  try {
    from_wire(frame, engine_->marker_names().size(), positions_, valid_, non_finite);
    const FusionFrame& f = engine_->process(frame.header.frame_index, positions_, valid_);
    regions_.write(to_wire_poses(f, engine_->model(), frame.header.source_stamp_ns));
    const wire::JointCentres joints =
        to_wire_joints(f, engine_->model(), frame.header.source_stamp_ns, engine_->inverse_kinematics());
    if (f.inverse_kinematics) ik_errors_ = joints.marker_errors;
    joints_.write(joints);
    last_frame_ = std::max(last_frame_, frame.header.frame_index);
    if (observer_) observer_(f, *engine_);
  } catch (const std::exception& e) {
    fail(e.what());
    return 0;
  }
  if (non_finite > 0)
    fail("motion/markers sample " + std::to_string(frame.header.frame_index) + ": " + std::to_string(non_finite) +
         " valid markers with non-finite coordinates treated as gaps");
  ++counters_.frames_out;
  // Frames held while the model was missing would measure the wait, not the service.
  if (frame.header.source_stamp_ns > 0 && !held) {
    latency_sum_s_ += static_cast<double>(bus::now_ns() - frame.header.source_stamp_ns) * 1e-9;
    ++latency_frames_;
    counters_.mean_latency_s = latency_sum_s_ / static_cast<double>(latency_frames_);
  }
  return 1;
}

int FusionNode::spin_once(std::chrono::milliseconds timeout) {
  if (runtime::holding_output(resume_, timeout, regions_, joints_)) {  // the markers wait in their reader
    take_model_and_markers();
    status_.update(report());
    return 0;
  }
  int fused = 0;
  auto first = frames_.take(timeout);
  take_model_and_markers();
  take_requests();
  auto handle = [&](wire::MarkerFrame&& f) {
    ++counters_.frames_in;
    if (!options_.stream_subject.empty() && f.subject != options_.stream_subject) return;
    gaps_.saw(f.subject, f.header.frame_index);
    if (!engine_) {
      pending_.push_back(std::move(f));
      if (pending_.size() > options_.max_pending_frames) pending_.pop_front(), ++counters_.frames_dropped;
      return;
    }
    fused += fuse(f, false);
  };
  if (engine_)
    while (!pending_.empty()) {
      fused += fuse(pending_.front(), true);
      pending_.pop_front();
    }
  if (first) handle(std::move(first->data));
  runtime::drain_within(frames_, [&](auto&& frame) { handle(std::forward<decltype(frame)>(frame)); });
  frame_file_.store(last_frame_, runtime::matched_readers(regions_, joints_));
  if (const auto from = failover_.poll(runtime::newest_frame_of(regions_, joints_))) {
    regions_.resend_from(*from);
    joints_.resend_from(*from);
  }
  status_.update(report());
  return fused;
}

runtime::StatusReport FusionNode::report() const {
  if (!model_) return report(runtime::State::starting, "waiting for a model");
  const std::string model = "'" + model_->subject + "' revision " + std::to_string(model_->revision);
  if (!marker_set_) return report(runtime::State::ready, "model " + model + ", waiting for a marker set");
  if (!engine_) return report(runtime::State::degraded, last_error_);
  std::string message =
      "fusing '" + marker_set_->subject + "' (" + std::to_string(marker_set_->names.size()) + " markers) onto " + model;
  if (engine_->inverse_kinematics())
    message += " by inverse kinematics";
  else if (!engine_->solver_note().empty())
    message += " by " + engine_->solver_note();
  if (!retargeting_off_.empty()) return report(runtime::State::degraded, message + "; " + retargeting_off_);
  return report(runtime::State::ready, message);
}

runtime::StatusReport FusionNode::report(runtime::State state, std::string message) const {
  runtime::StatusReport r{.state = state,
                          .model_revision = counters_.model_revision,
                          .frames_in = counters_.frames_in,
                          .frames_out = counters_.frames_out,
                          .frames_dropped = counters_.frames_dropped,
                          .bad_samples = counters_.bad_samples,
                          .mean_latency_s = counters_.mean_latency_s,
                          .message = std::move(message)};
  runtime::add_stream_health(r, gaps_, last_frame_, failover_);
  if (ik_errors_)
    r.figures = {{"markers_used", static_cast<double>(ik_errors_->markers_used), ""},
                 {"marker_error_total_squared", ik_errors_->total_squared_error, "m^2"},
                 {"marker_error_rms", ik_errors_->rms, "m"},
                 {"marker_error_max", ik_errors_->max, "m"}};
  return r;
}

}  // namespace msk::fusion
