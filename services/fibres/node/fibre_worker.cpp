#include <fibres_node/fibre_worker.hpp>

#include <runtime/worker_priority.hpp>

#include <algorithm>
#include <exception>

namespace msk::fibres {

FibreWorker::FibreWorker(std::shared_ptr<const model::PatientModel> model, size_t muscle, FibresNodeOptions options,
                         Done done, size_t queue, std::shared_ptr<BasisCache> bases)
    : model_(std::move(model)),
      muscle_(muscle),
      options_(std::move(options)),
      done_(std::move(done)),
      bases_(std::move(bases)),
      mailbox_(queue),
      thread_([this](const std::stop_token& stop) { run(stop); }) {}

FibreWorker::~FibreWorker() {
  // The join must come before any member the thread uses goes away.
  stop();
}

void FibreWorker::stop() {
  mailbox_.close();
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
}

void FibreWorker::post(FibreJob job) { mailbox_.post(std::move(job)); }

bool FibreWorker::wait_idle(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  {
    std::unique_lock lock(mutex_);
    if (!ready_changed_.wait_until(lock, deadline, [this] { return ready_; })) return false;
  }
  return mailbox_.wait_idle(std::chrono::duration_cast<std::chrono::milliseconds>(
      std::max(deadline - std::chrono::steady_clock::now(), std::chrono::steady_clock::duration::zero())));
}

std::shared_ptr<const MuscleDecomposition> FibreWorker::decomposition() const {
  std::lock_guard lock(mutex_);
  return decomposition_;
}

std::string FibreWorker::decomposition_error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

void FibreWorker::run(const std::stop_token& stop) {
  runtime::lower_worker_priority();
  decompose();
  while (mailbox_.wait(stop)) {
    evaluate(mailbox_.take());
    ++completed_;
    mailbox_.finish();
  }
}

void FibreWorker::decompose() {
  std::shared_ptr<MuscleDecomposition> decomposition;
  std::string error;
  try {
    decomposition = std::make_shared<MuscleDecomposition>(*model_, muscle_, options_, bases_.get());
  } catch (const std::exception& e) {
    error = e.what();  // names the muscle
  }
  {
    std::lock_guard lock(mutex_);
    decomposition_ = std::move(decomposition);
    error_ = std::move(error);
    ready_ = true;
  }
  ready_changed_.notify_all();
}

void FibreWorker::evaluate(const FibreJob& job) {
  const auto& muscle = model_->muscles[muscle_].name;
  FibreResult r{
      .subject = model_->subject, .muscle = muscle, .header = job.header, .decomposition = decomposition_.get()};
  const std::string where = "muscle " + muscle + " frame " + std::to_string(job.header.frame_index) + ": ";
  if (!decomposition_) {
    r.error = where + "no fibres: " + error_;
  } else {
    try {
      if (options_.mode == FibreMode::embedded)
        decomposition_->embedded(job.vertices, frame_);
      else
        decomposition_->kinematic(job.motions, frame_);
      r.frame = &frame_;
      if (options_.mode == FibreMode::kinematic && !job.variations.empty()) {
        kinematic_moment_arms(job);
        r.moment_arm_coordinates = &coordinates_;
        r.moment_arms = &moment_arms_;
      }
      if (options_.mode == FibreMode::embedded && !job.derivative_coordinates.empty()) {
        moment_arms_ = decomposition_->embedded_moment_arms(job.vertices, job.vertex_derivatives,
                                                            job.derivative_coordinates.size());
        r.moment_arm_coordinates = &job.derivative_coordinates;
        r.moment_arms = &moment_arms_;
      }
    } catch (const std::exception& e) {
      r.error = where + e.what();
    }
  }
  done_(r);
}

void FibreWorker::kinematic_moment_arms(const FibreJob& job) {
  const size_t k = job.variations.size(), n = frame_.lengths.size();
  coordinates_.clear();
  moment_arms_.assign(n * k, 0.0f);
  for (size_t c = 0; c < k; ++c) {
    const auto& v = job.variations[c];
    coordinates_.push_back(v.coordinate);
    std::array<std::vector<double>, 2> lengths;
    for (size_t side = 0; side < 2; ++side) {
      decomposition_->kinematic(v.motions[side], moved_);
      lengths[side] = moved_.lengths;
    }
    store_moment_arms(lengths[0], lengths[1], v.step, c, k, moment_arms_);
  }
}

}  // namespace msk::fibres
