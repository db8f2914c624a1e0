#include <wrapping_node/wrapping_node.hpp>

#include <wrapping/neighbours.hpp>

#include <model/joint_angles.hpp>
#include <model/region_poses.hpp>
#include <runtime/drain.hpp>

#include <algorithm>
#include <cmath>
#include <thread>

namespace msk::wrapping {
namespace {

/// The muscle's lines, each with its moment arms about the coordinates it crosses.
wire::LineOfActionPaths to_wire(const MuscleLines& m, const std::string& subject, const wire::FrameHeader& h,
                                const MomentArmSolver& arms, const std::vector<model::Pose>& motions,
                                const std::map<std::string, double>& coordinates) {
  wire::LineOfActionPaths out{.subject = subject, .muscle = m.muscle, .header = h};
  for (const auto& l : m.lines) {
    wire::WrappedLine w{.name = l.name, .length = l.length, .wrapped = l.wrapped};
    for (const auto& p : l.points) w.points.push_back({p.x(), p.y(), p.z()});
    const auto crossed = arms.crossed(l);
    const auto r = arms.moment_arms(l, motions, coordinates, crossed);
    for (size_t k = 0; k < r.size(); ++k)
      if (crossed[k]) w.moment_arm_coordinates.push_back(arms.coordinates()[k]), w.moment_arms.push_back(r[k]);
    out.lines.push_back(std::move(w));
  }
  return out;
}

}  // namespace

WrappingNode::WrappingNode(const bus::Participant& participant, WrappingNodeOptions options)
    : options_(std::move(options)),
      worker_queue_(runtime::mailbox_capacity(participant.options().streams.mode == bus::StreamMode::lossless)),
      assembler_(participant, options_.model_subject),
      poses_(participant, topics::regions, bus::QosProfile::stream, options_.stream_depth),
      failover_(participant, options_.replica.failover),
      lines_(participant, topics::lines, bus::qos_for(bus::QosProfile::stream, options_.stream_depth),
             failover_.retain(), [](const wire::LineOfActionPaths& s) { return s.subject + "/" + s.muscle; }),
      meshes_(participant, topics::meshes, bus::qos_for(bus::QosProfile::stream, options_.stream_depth),
              failover_.retain(), [](const wire::DeformedMesh& s) { return s.subject + "/" + s.muscle; }),
      status_(participant, "wrapping"),
      frame_file_(options_.replica.frame_file(status_.service())),
      gaps_(frame_file_.previous()),
      resume_(frame_file_.previous_readers()),
      matches_(participant, status_.service()),
      lossless_(participant.options().streams.mode == bus::StreamMode::lossless) {
  matches_.watch(poses_);
}

WrappingNode::~WrappingNode() { workers_.clear(); }

WrappingCounters WrappingNode::counters() const {
  std::lock_guard lock(mutex_);
  WrappingCounters c = counters_;
  c.meshes_dropped = 0;
  for (const auto& w : workers_)
    if (w) c.meshes_dropped += w->dropped();
  return c;
}

std::string WrappingNode::last_error() const {
  std::lock_guard lock(mutex_);
  return last_error_;
}

void WrappingNode::fail(const std::string& what, bool muscle) {
  // Called from worker threads too: only record; the node thread reports on status.
  std::lock_guard lock(mutex_);
  ++(muscle ? counters_.muscle_errors : counters_.bad_samples);
  last_error_ = what;
  error_pending_ = true;
}

void WrappingNode::rebuild(model::PatientModel m) {
  workers_.clear();
  solver_.reset();
  arms_.reset();
  model_ = std::make_shared<const model::PatientModel>(std::move(m));
  {
    std::lock_guard lock(mutex_);
    counters_.model_revision = model_->revision;
  }
  coordinates_.clear();
  in_share_.assign(model_->muscles.size(), false);
  for (size_t k : options_.share.select(*model_)) in_share_[k] = true;
  if (const auto missing = options_.share.missing(*model_); !missing.empty())
    fail("model '" + model_->subject + "' has no muscle " + model::join_names(missing), false);
  try {
    solver_ = std::make_unique<LineOfActionSolver>(*model_, options_.wrap);
    arms_ = std::make_unique<MomentArmSolver>(*model_);
  } catch (const std::exception& e) {
    fail("model '" + model_->subject + "' revision " + std::to_string(model_->revision) + ": " + e.what(), false);
    solver_.reset();
    arms_.reset();
    return;
  }
  if (!options_.deform) return;
  const int hw = static_cast<int>(std::thread::hardware_concurrency());
  const int parallel = options_.parallel_muscles > 0 ? options_.parallel_muscles : std::max(2, hw - 1);
  // FIFO-fair: with fewer slots than muscles every muscle still gets its turn.
  auto slots = std::make_shared<FairSlots>(parallel);
  // The rest lines: the lines with every region at rest.
  LineOfActionSolver rest(*model_, options_.wrap);
  const auto& at_rest = rest.solve(std::vector<model::Pose>(model_->regions.size()), {});
  const auto keep_out = impenetrability();
  for (size_t k = 0; k < model_->muscles.size(); ++k) {
    if (!in_share_[k]) {
      workers_.push_back(nullptr);
      continue;
    }
    std::vector<std::vector<Eigen::Vector3d>> lines;
    for (const auto& l : at_rest[k].lines) lines.push_back(l.points);
    workers_.push_back(std::make_unique<MuscleWorker>(
        model_, k, std::move(lines), options_.deformation, [this](MuscleResult&& r) { finished(std::move(r)); }, slots,
        keep_out[k], worker_queue_));
  }
}

std::vector<Impenetrability> WrappingNode::impenetrability() {
  std::vector<Impenetrability> out(model_->muscles.size());
  for (auto& k : out) k.bones = options_.deformation.bone_impenetrability;
  if (!options_.muscle_impenetrability) return out;
  std::vector<std::pair<size_t, size_t>> pairs;
  try {
    pairs = neighbouring_muscles(*model_);
  } catch (const std::exception& e) {
    fail("model '" + model_->subject + "': no muscle-muscle impenetrability: " + e.what(), false);
    return out;
  }
  const auto surfaces = std::make_shared<LatestSurfaces>(model_->muscles.size());
  for (auto& k : out) k.surfaces = surfaces;
  for (const auto& [a, b] : pairs) {
    out[a].neighbours.push_back(b);
    out[b].neighbours.push_back(a);
  }
  return out;
}

void WrappingNode::finished(MuscleResult&& r) {
  if (observer_) observer_(r);
  if (!r.error.empty()) return fail(r.error, true);
  const auto& f = *r.frame;
  wire::DeformedMesh out{
      .subject = model_->subject,
      .muscle = r.muscle,
      .header = {
          .frame_index = r.frame_index, .source_stamp_ns = r.source_stamp_ns, .model_revision = model_->revision}};
  out.vertices.reserve(static_cast<size_t>(f.vertices.size()));
  for (Eigen::Index i = 0; i < f.vertices.rows(); ++i)
    for (int k = 0; k < 3; ++k) out.vertices.push_back(static_cast<float>(f.vertices(i, k)));
  out.diagnostics = {.volume_error_percent = f.volume_error_percent,
                     .penetrating_vertices = static_cast<uint32_t>(std::max(0, f.penetrating_vertices)),
                     .attachment_drift = f.attachment_drift_m,
                     .solve_time_s = f.solve_time_s,
                     .iterations = static_cast<uint32_t>(f.iterations)};
  out.derivative_coordinates = r.derivative_coordinates;
  for (const auto& d : r.derivatives)
    for (Eigen::Index i = 0; i < d.rows(); ++i)
      for (int k = 0; k < 3; ++k) out.vertex_derivatives.push_back(static_cast<float>(d(i, k)));
  // Outside the node lock: the mesh writer is used only by the workers and each bus writer
  // serialises its own writes, so one muscle's (large) mesh write does not hold up the
  // node thread's lines writes and counters, nor the other muscles. Counted once written.
  meshes_.write(out);
  std::lock_guard lock(mutex_);
  ++counters_.meshes_out;
}

void WrappingNode::handle(const wire::RegionPoses& sample) {
  {
    std::lock_guard lock(mutex_);
    ++counters_.frames_in;
  }
  if (!model_ || !solver_) return;
  if (sample.subject != model_->subject) return;
  gaps_.saw(sample.subject, sample.header.frame_index);
  // Regions missing from the sample get a NaN pose: the muscles that need them report it.
  auto [motions, missing] = model::sample_motions(*model_, sample);
  const std::string frame = "motion/regions sample " + std::to_string(sample.header.frame_index);
  if (!missing.empty()) fail(frame + ": no pose for region(s) " + model::join_names(missing), false);
  coordinates_ = model::coordinate_values(*model_, motions, coordinates_);
  const auto& all = solver_->solve(motions, coordinates_);
  const wire::FrameHeader header{.frame_index = sample.header.frame_index,
                                 .source_stamp_ns = sample.header.source_stamp_ns,
                                 .model_revision = model_->revision};
  for (size_t k = 0; k < all.size(); ++k) {
    if (!in_share_[k]) continue;
    if (!all[k].error.empty()) {
      fail(frame + ": " + all[k].error, true);
      continue;
    }
    {
      std::lock_guard lock(mutex_);
      lines_.write(to_wire(all[k], model_->subject, header, *arms_, motions, coordinates_));
      ++counters_.line_sets_out;
    }
    last_frame_ = std::max(last_frame_, header.frame_index);
    if (k < workers_.size() && workers_[k]) {
      MuscleJob job{.frame_index = header.frame_index, .source_stamp_ns = header.source_stamp_ns, .motions = motions};
      for (const auto& l : all[k].lines) job.lines.push_back(l.points);
      if (options_.surface_derivatives) job.variations = variations(k, all[k], motions);
      workers_[k]->post(std::move(job));
    }
  }
}

std::vector<CoordinateVariation> WrappingNode::variations(size_t muscle, const MuscleLines& lines,
                                                          const std::vector<model::Pose>& motions) {
  std::vector<bool> crossed(arms_->coordinates().size(), false);
  for (const auto& l : lines.lines) {
    const auto c = arms_->crossed(l);
    for (size_t a = 0; a < c.size(); ++a) crossed[a] = crossed[a] || c[a];
  }
  std::vector<CoordinateVariation> out;
  const double h = options_.derivative_step;
  for (size_t a = 0; a < crossed.size(); ++a) {
    if (!crossed[a]) continue;
    CoordinateVariation v{.coordinate = arms_->coordinates()[a], .step = h, .motions = {}, .lines = {}};
    for (int side = 0; side < 2; ++side) {
      auto m = motions;
      auto q = coordinates_;
      arms_->advance(a, side == 0 ? h : -h, m, q);
      const auto moved = solver_->solve_muscle(muscle, m, q, false);
      if (!moved.error.empty()) throw std::invalid_argument(moved.error);
      for (const auto& l : moved.lines) v.lines[size_t(side)].push_back(l.points);
      v.motions[size_t(side)] = std::move(m);
    }
    out.push_back(std::move(v));
  }
  return out;
}

int WrappingNode::spin_once(std::chrono::milliseconds timeout) {
  if (runtime::holding_output(resume_, timeout, lines_, meshes_)) {  // the poses wait in their reader
    if (auto m = assembler_.poll()) rebuild(std::move(*m));
    status_.update(report(ready_state(), ready_message()));
    return 0;
  }
  auto first = poses_.take(timeout);
  if (auto m = assembler_.poll()) rebuild(std::move(*m));
  int n = 0;
  auto process = [&](const wire::RegionPoses& s) {
    try {
      handle(s);
      ++n;
    } catch (const std::exception& e) {
      fail("motion/regions sample " + std::to_string(s.header.frame_index) + ": " + e.what(), false);
    }
  };
  if (first) process(first->data);
  runtime::drain_within(poses_, [&](const wire::RegionPoses& s) { process(s); });
  frame_file_.store(last_frame_, runtime::matched_readers(lines_, meshes_));
  if (const auto from = failover_.poll(runtime::newest_frame_of(lines_, meshes_))) {
    std::lock_guard lock(mutex_);
    lines_.resend_from(*from);
    meshes_.resend_from(*from);
  }
  bool error = false;
  std::string message;
  {
    std::lock_guard lock(mutex_);
    error = error_pending_;
    error_pending_ = false;
    message = last_error_;
  }
  status_.update(report(error ? runtime::State::degraded : ready_state(), error ? message : ready_message()));
  return n;
}

bool WrappingNode::wait_idle(std::chrono::milliseconds timeout) {
  for (auto& w : workers_)
    if (w && !w->wait_idle(timeout)) return false;
  return true;
}

bool WrappingNode::awaiting_source() const { return lossless_ && poses_.matched() == 0; }

runtime::State WrappingNode::ready_state() const {
  return solver_ && !awaiting_source() ? runtime::State::ready : runtime::State::starting;
}

std::string WrappingNode::ready_message() const {
  if (!model_) return "waiting for a model";
  if (!solver_) return "model '" + model_->subject + "' revision " + std::to_string(model_->revision) + " refused";
  const auto taken = static_cast<size_t>(std::count(in_share_.begin(), in_share_.end(), true));
  return "following '" + model_->subject + "' revision " + std::to_string(model_->revision) + ", " +
         options_.share.describe() + ": " + std::to_string(taken) + " of " + std::to_string(model_->muscles.size()) +
         " muscles" + (awaiting_source() ? std::string("; lossless: waiting for a writer of ") + topics::regions : "");
}

runtime::StatusReport WrappingNode::report(runtime::State state, std::string message) const {
  const WrappingCounters c = counters();
  runtime::StatusReport r{.state = state,
                          .model_revision = c.model_revision,
                          .frames_in = c.frames_in,
                          // Its product: the deformed surfaces, or without deformation the line sets.
                          .frames_out = options_.deform ? c.meshes_out : c.line_sets_out,
                          .frames_dropped = c.meshes_dropped,
                          .bad_samples = c.bad_samples + c.muscle_errors,
                          .message = std::move(message)};
  runtime::add_stream_health(r, gaps_, last_frame_, failover_);
  return r;
}

}  // namespace msk::wrapping
