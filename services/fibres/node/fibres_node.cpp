#include <fibres_node/fibres_node.hpp>

#include <model/joint_angles.hpp>
#include <runtime/drain.hpp>

#include "fibres_wire.hpp"

#include <model/region_poses.hpp>

#include <exception>

namespace msk::fibres {
namespace {

std::string describe(const msk::wire::RegionPoses& sample) {
  return "motion/regions sample " + std::to_string(sample.header.frame_index);
}

}  // namespace

FibresNode::FibresNode(const bus::Participant& participant, FibresNodeOptions options)
    : options_(std::move(options)),
      worker_queue_(runtime::mailbox_capacity(participant.options().streams.mode == bus::StreamMode::lossless)),
      assembler_(participant, options_.model_subject),
      failover_(participant, options_.replica.failover),
      fibres_(participant, topics::fibres, bus::qos_for(bus::QosProfile::stream, options_.stream_depth),
              failover_.retain(), [](const msk::wire::FibreSet& s) { return s.subject + "/" + s.muscle; }),
      status_(participant, "fibres"),
      frame_file_(options_.replica.frame_file(status_.service())),
      gaps_(frame_file_.previous()),
      resume_(frame_file_.previous_readers()),
      matches_(participant, status_.service()),
      lossless_(participant.options().streams.mode == bus::StreamMode::lossless) {
  if (options_.mode == FibreMode::embedded)
    matches_.watch(meshes_.emplace(participant, topics::meshes, bus::QosProfile::stream, options_.stream_depth));
  else
    matches_.watch(poses_.emplace(participant, topics::regions, bus::QosProfile::stream, options_.stream_depth));
  if (options_.vtp_dir) series_.emplace(*options_.vtp_dir, options_.series_rate_hz);
}

FibresNode::~FibresNode() { workers_.clear(); }

FibresCounters FibresNode::counters() const {
  std::lock_guard lock(mutex_);
  FibresCounters c = counters_;
  c.decompositions = retired_decompositions_;
  c.dropped = retired_dropped_;
  c.bases_reused = bases_->reuses();
  for (const auto& w : workers_) {
    c.decompositions += w->decomposition() ? 1 : 0;
    c.dropped += w->dropped();
  }
  return c;
}

std::string FibresNode::last_error() const {
  std::lock_guard lock(mutex_);
  return last_error_;
}

std::shared_ptr<const MuscleDecomposition> FibresNode::decomposition(const std::string& muscle) const {
  const auto it = muscle_index_.find(muscle);
  return it == muscle_index_.end() ? nullptr : workers_[it->second]->decomposition();
}

bool FibresNode::wait_for_sources(size_t n, std::chrono::milliseconds timeout) const {
  return meshes_ ? meshes_->wait_for_matched(n, timeout) : poses_->wait_for_matched(n, timeout);
}

void FibresNode::fail(const std::string& what, bool muscle) {
  // Called from worker threads too: only record; the spinning thread reports on status.
  std::lock_guard lock(mutex_);
  ++(muscle ? counters_.muscle_errors : counters_.bad_samples);
  last_error_ = what;
  error_pending_ = true;
}

void FibresNode::rebuild(model::PatientModel m) {
  if (model_ && m.subject == model_->subject && m.revision == model_->revision) return;  // decomposed already
  std::vector<std::unique_ptr<FibreWorker>> retired;
  {
    std::lock_guard lock(mutex_);
    retired.swap(workers_);
  }
  // Stopped outside the lock (a finishing frame takes it): one still decomposing finishes first.
  for (auto& w : retired) {
    w->stop();
    std::lock_guard lock(mutex_);
    retired_decompositions_ += w->decomposition() ? 1 : 0;
    retired_dropped_ += w->dropped();
  }
  retired.clear();
  model_ = std::make_shared<const model::PatientModel>(std::move(m));
  arms_.reset();
  coordinates_.clear();
  if (options_.mode == FibreMode::kinematic) try {
      arms_ = std::make_unique<wrapping::MomentArmSolver>(*model_);
    } catch (const std::invalid_argument& e) {
      fail("model '" + model_->subject + "': no fibre moment arms: " + e.what(), false);
    }
  muscle_index_.clear();
  other_shares_.clear();
  for (const auto& mu : model_->muscles) other_shares_.insert(mu.name);
  if (const auto missing = options_.share.missing(*model_); !missing.empty())
    fail("model '" + model_->subject + "' has no muscle " + model::join_names(missing), false);
  std::vector<std::unique_ptr<FibreWorker>> workers;
  const auto selected = options_.share.select(*model_);
  std::set<std::string> names;
  for (size_t k : selected) names.insert(model_->muscles[k].name);
  bases_->keep_only(names);
  for (size_t k : selected) {
    muscle_index_[model_->muscles[k].name] = workers.size();
    other_shares_.erase(model_->muscles[k].name);
    workers.push_back(std::make_unique<FibreWorker>(
        model_, k, options_, [this](const FibreResult& r) { finished(r); }, worker_queue_, bases_));
  }
  std::lock_guard lock(mutex_);
  workers_ = std::move(workers);
  counters_.model_revision = model_->revision;
}

FibreWorker* FibresNode::worker_for(const std::string& muscle, const std::string& sample) {
  const auto it = muscle_index_.find(muscle);
  if (it != muscle_index_.end()) return workers_[it->second].get();
  if (other_shares_.contains(muscle)) return nullptr;
  fail(sample + ": muscle " + muscle + " is not in model '" + model_->subject + "'", false);
  return nullptr;
}

bool FibresNode::same_revision(const msk::wire::FrameHeader& header, const std::string& sample) {
  if (header.model_revision == model_->revision) return true;
  fail(sample + ": computed against model revision " + std::to_string(header.model_revision) + ", following " +
           std::to_string(model_->revision),
       false);
  return false;
}

void FibresNode::handle(msk::wire::DeformedMesh&& sample) {
  if (sample.subject != model_->subject) return;  // another subject's muscles
  const std::string name = describe(sample);
  FibreWorker* worker = worker_for(sample.muscle, name);
  if (!worker || !same_revision(sample.header, name)) return;
  gaps_.saw(sample.subject + "/" + sample.muscle, sample.header.frame_index);
  // Without its mesh part the muscle has no decomposition, which its worker reports.
  if (const auto* part = model_->find_mesh(model_->find_muscle(sample.muscle)->mesh_part)) {
    try {
      check_mesh_sample(sample, part->mesh.vertices.rows());
    } catch (const std::invalid_argument& e) {
      return fail(e.what(), false);
    }
  }
  worker->post({.header = sample.header,
                .vertices = std::move(sample.vertices),
                .motions = {},
                .derivative_coordinates = std::move(sample.derivative_coordinates),
                .vertex_derivatives = std::move(sample.vertex_derivatives)});
}

void FibresNode::handle(const msk::wire::RegionPoses& sample) {
  if (sample.subject != model_->subject) return;
  const std::string name = describe(sample);
  if (!same_revision(sample.header, name)) return;
  gaps_.saw(sample.subject, sample.header.frame_index);
  auto motions = model::sample_motions(*model_, sample);
  // A muscle whose region has no pose reports it (naming the region) from its worker.
  if (!motions.missing.empty()) fail(name + ": no pose for region(s) " + model::join_names(motions.missing), false);
  std::vector<FibreJob::Variation> none;
  if (arms_ && motions.missing.empty()) coordinates_ = model::coordinate_values(*model_, motions.motions, coordinates_);
  for (auto& w : workers_)
    w->post({.header = sample.header,
             .vertices = {},
             .motions = motions.motions,
             .derivative_coordinates = {},
             .vertex_derivatives = {},
             .variations = arms_ && motions.missing.empty() ? variations(w->muscle(), motions.motions) : none});
}

std::vector<FibreJob::Variation> FibresNode::variations(size_t muscle, const std::vector<model::Pose>& motions) const {
  const auto& mu = model_->muscles[muscle];
  wrapping::LinePath ends;  // the fibres' ends: their origin and insertion regions
  std::vector<FibreJob::Variation> out;
  const auto origin = model_->region_index(mu.origin_region), insertion = model_->region_index(mu.insertion_region);
  if (!origin || !insertion || *origin == *insertion) return out;
  ends.point_regions = {*origin, *insertion};
  const auto crossed = arms_->crossed(ends);
  constexpr double h = 1e-3;  // rad: the blend is smooth, so this is far inside its curvature
  for (size_t a = 0; a < crossed.size(); ++a) {
    if (!crossed[a]) continue;
    FibreJob::Variation v{.coordinate = arms_->coordinates()[a], .step = h, .motions = {}};
    for (size_t side = 0; side < 2; ++side) {
      auto m = motions;
      auto q = coordinates_;
      arms_->advance(a, side == 0 ? h : -h, m, q);
      v.motions[side] = std::move(m);
    }
    out.push_back(std::move(v));
  }
  return out;
}

template <class T>
int FibresNode::drain(std::optional<bus::Reader<T>>& reader, std::chrono::milliseconds timeout) {
  int n = 0;
  auto process = [&](T&& s) {
    {
      std::lock_guard lock(mutex_);
      ++counters_.frames_in;
    }
    if (!model_) return;
    const uint64_t frame = s.header.frame_index;
    try {
      handle(std::move(s));
      ++n;
    } catch (const std::exception& e) {
      fail(reader->topic() + " sample " + std::to_string(frame) + ": " + e.what(), false);
    }
  };
  if (auto first = reader->take(timeout)) process(std::move(first->data));
  runtime::drain_within(*reader, process);
  return n;
}

int FibresNode::spin_once(std::chrono::milliseconds timeout) {
  if (auto m = assembler_.poll()) rebuild(std::move(*m));
  if (runtime::holding_output(resume_, timeout, fibres_)) {  // the meshes or poses wait in their reader
    report_status();
    return 0;
  }
  const int n = meshes_ ? drain(meshes_, timeout) : drain(poses_, timeout);
  frame_file_.store(last_frame_.load(), runtime::matched_readers(fibres_));
  if (const auto from = failover_.poll(runtime::newest_frame_of(fibres_))) fibres_.resend_from(*from);
  report_status();
  return n;
}

void FibresNode::report_status() {
  bool error = false;
  std::string message;
  {
    std::lock_guard lock(mutex_);
    error = error_pending_;
    error_pending_ = false;
    message = last_error_;
  }
  status_.update(error ? report(runtime::State::degraded, std::move(message)) : report());
}

runtime::StatusReport FibresNode::report() const {
  if (!model_) return report(runtime::State::starting, "waiting for a model");
  size_t decomposed = 0;
  for (const auto& [name, k] : muscle_index_) decomposed += workers_[k]->decomposition() ? 1 : 0;
  const std::string done = std::string(to_string(options_.mode)) + " mode, " + options_.share.describe() + ": " +
                           std::to_string(decomposed) + " of " + std::to_string(muscle_index_.size()) +
                           " muscles decomposed (model has " + std::to_string(model_->muscles.size()) + ")";
  if (decomposed == muscle_index_.size() && lossless_ && (meshes_ ? meshes_->matched() : poses_->matched()) == 0)
    return report(runtime::State::starting, done + "; lossless: waiting for a writer of " +
                                                (meshes_ ? topics::meshes : topics::regions));
  return report(decomposed == muscle_index_.size() ? runtime::State::ready : runtime::State::starting, done);
}

runtime::StatusReport FibresNode::report(runtime::State state, std::string message) const {
  const FibresCounters c = counters();
  runtime::StatusReport r{.state = state,
                          .model_revision = c.model_revision,
                          .frames_in = c.frames_in,
                          .frames_out = c.fibre_sets_out,
                          .frames_dropped = c.dropped,
                          .bad_samples = c.bad_samples + c.muscle_errors,
                          .mean_latency_s = c.mean_latency_s,
                          .message = std::move(message)};
  runtime::add_stream_health(r, gaps_, last_frame_.load(), failover_);
  return r;
}

void FibresNode::finished(const FibreResult& r) {
  // On a worker thread: nothing may escape (it would end the process).
  try {
    if (observer_) observer_(r);
    if (!r.frame) return fail(r.error, true);
    publish(r);
    if (series_) series_->add(r);  // after publishing: a file that cannot be written holds nothing up
  } catch (const std::exception& e) {
    fail("muscle " + r.muscle + " frame " + std::to_string(r.header.frame_index) + ": " + e.what(), true);
  }
}

void FibresNode::publish(const FibreResult& r) {
  auto out = to_wire(*r.frame, r.decomposition->rest_lengths(), r.subject, r.muscle, r.header);
  if (r.moment_arms) out.moment_arm_coordinates = *r.moment_arm_coordinates, out.moment_arms = *r.moment_arms;
  fibres_.write(out);
  for (uint64_t seen = last_frame_.load(); r.header.frame_index > seen;)
    if (last_frame_.compare_exchange_weak(seen, r.header.frame_index)) break;
  std::lock_guard lock(mutex_);
  ++counters_.fibre_sets_out;
  latency_sum_s_ += static_cast<double>(bus::now_ns() - r.header.source_stamp_ns) * 1e-9;
  counters_.mean_latency_s = latency_sum_s_ / static_cast<double>(counters_.fibre_sets_out);
}

std::vector<std::filesystem::path> FibresNode::finish_series() const {
  return series_ ? series_->finish() : std::vector<std::filesystem::path>{};
}

bool FibresNode::wait_idle(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (auto& w : workers_)
    if (!w->wait_idle(std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now())))
      return false;
  return true;
}

}  // namespace msk::fibres
