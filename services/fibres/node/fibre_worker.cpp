#include "fibre_worker.hpp"

#include <exception>

namespace msk::fibres {

FibreWorker::FibreWorker(std::shared_ptr<const model::PatientModel> model, size_t muscle, FibresNodeOptions options,
                         Done done)
    : model_(std::move(model)),
      muscle_(muscle),
      options_(std::move(options)),
      done_(std::move(done)),
      thread_([this](std::stop_token stop) { run(stop); }) {}

FibreWorker::~FibreWorker() {
  // The join must come before any member the thread uses goes away.
  stop();
}

void FibreWorker::stop() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
}

void FibreWorker::post(FibreJob job) {
  {
    std::lock_guard lock(mutex_);
    if (slot_) ++dropped_;
    slot_ = std::move(job);
  }
  wake_.notify_one();
}

bool FibreWorker::wait_idle(std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  return idle_.wait_for(lock, timeout, [this] { return ready_ && !slot_ && !busy_; });
}

std::shared_ptr<const MuscleDecomposition> FibreWorker::decomposition() const {
  std::lock_guard lock(mutex_);
  return decomposition_;
}

std::string FibreWorker::decomposition_error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

void FibreWorker::run(std::stop_token stop) {
  decompose();
  while (auto job = take_job(stop)) {
    evaluate(*job);
    ++completed_;
    finish_job();
  }
}

void FibreWorker::decompose() {
  std::shared_ptr<MuscleDecomposition> decomposition;
  std::string error;
  try {
    decomposition = std::make_shared<MuscleDecomposition>(*model_, muscle_, options_);
  } catch (const std::exception& e) {
    error = e.what();  // names the muscle
  }
  {
    std::lock_guard lock(mutex_);
    decomposition_ = std::move(decomposition);
    error_ = std::move(error);
    ready_ = true;
  }
  idle_.notify_all();
}

std::optional<FibreJob> FibreWorker::take_job(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  if (!wake_.wait(lock, stop, [this] { return slot_.has_value(); }) || stop.stop_requested()) return std::nullopt;
  // Marking busy in the same section as emptying the slot keeps wait_idle from seeing a gap.
  std::optional<FibreJob> job = std::move(slot_);
  slot_.reset();
  busy_ = true;
  return job;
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
    } catch (const std::exception& e) {
      r.error = where + e.what();
    }
  }
  done_(r);
}

void FibreWorker::finish_job() {
  {
    std::lock_guard lock(mutex_);
    busy_ = false;
  }
  idle_.notify_all();
}

}  // namespace msk::fibres
