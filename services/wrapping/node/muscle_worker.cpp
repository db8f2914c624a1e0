#include <wrapping_node/muscle_worker.hpp>

#include <runtime/worker_priority.hpp>

#include <chrono>

namespace msk::wrapping {
namespace {

/// The options with push-out on exactly when the muscle keeps out of something.
DeformationOptions with_push_out(DeformationOptions o, const Impenetrability& keep_out) {
  o.bone_impenetrability = keep_out.bones || !keep_out.neighbours.empty();
  return o;
}

}  // namespace

MuscleWorker::MuscleWorker(std::shared_ptr<const model::PatientModel> model, size_t muscle,
                           std::vector<std::vector<Eigen::Vector3d>> rest_lines, DeformationOptions options,
                           std::function<void(MuscleResult&&)> done, std::shared_ptr<FairSlots> slots,
                           Impenetrability keep_out, size_t queue)
    : model_(std::move(model)),
      muscle_(muscle),
      rest_lines_(std::move(rest_lines)),
      options_(with_push_out(options, keep_out)),
      done_(std::move(done)),
      slots_(std::move(slots)),
      keep_out_(std::move(keep_out)),
      mailbox_(queue),
      thread_([this](const std::stop_token& stop) { run(stop); }) {}

MuscleWorker::~MuscleWorker() {
  // The stop token wakes both waits (frame and CPU slot); the join must come before any
  // member the thread uses goes away.
  mailbox_.close();
  thread_.request_stop();
  thread_.join();
}

void MuscleWorker::post(MuscleJob job) { mailbox_.post(std::move(job)); }

bool MuscleWorker::wait_idle(std::chrono::milliseconds timeout) { return mailbox_.wait_idle(timeout); }

void MuscleWorker::run(const std::stop_token& stop) {
  runtime::lower_worker_priority();
  setup();
  while (mailbox_.wait(stop)) {
    std::optional<MuscleResult> r = deform_next(stop);
    if (!r) return;
    done_(std::move(*r));
    ++completed_;
    mailbox_.finish();
  }
}

void MuscleWorker::setup() {
  const auto& m = model_->muscles[muscle_];
  try {
    const model::MeshPart* part = model_->find_mesh(m.mesh_part);
    if (!part) throw std::invalid_argument("mesh part " + m.mesh_part + " is not in the model");
    origin_ = model_->required_region_index(m.origin_region, "muscle " + m.name);
    insertion_ = model_->required_region_index(m.insertion_region, "muscle " + m.name);
    deformer_ = std::make_unique<MuscleDeformer>(part->mesh, rest_lines_, m.origin_area, m.insertion_area, options_);
    if (keep_out_.bones)
      for (const auto& b : model_->meshes)
        if (b.kind == model::PartKind::bone && (b.region == m.origin_region || b.region == m.insertion_region)) {
          auto tree = std::make_unique<geometry::AabbTree>(b.mesh);
          auto clearance = deformer_->clearance(*tree);  // throws for an open bone: a setup error
          bones_.push_back({std::move(tree), model_->required_region_index(b.region, "muscle " + m.name), std::move(clearance)});
        }
  } catch (const std::exception& e) {
    setup_error_ = "muscle " + m.name + ": " + e.what();
  }
}

std::optional<MuscleResult> MuscleWorker::deform_next(const std::stop_token& stop) {
  // The frame stays in the mailbox until a CPU slot is granted: live, frames posted meanwhile
  // replace it (counted as dropped), so the frame deformed is the newest at that moment.
  FairSlots::Lease cpu(*slots_, stop);
  if (!cpu || stop.stop_requested()) return std::nullopt;
  return deform(mailbox_.take());
}

MuscleResult MuscleWorker::deform(const MuscleJob& job) {
  MuscleResult r{
      .muscle = model_->muscles[muscle_].name, .frame_index = job.frame_index, .source_stamp_ns = job.source_stamp_ns};
  if (!setup_error_.empty()) {
    r.error = setup_error_;
    return r;
  }
  try {
    r.frame = surface(job.motions, job.lines);
    if (keep_out_.surfaces) {
      geometry::TriangleMesh now = model_->find_mesh(model_->muscles[muscle_].mesh_part)->mesh;
      now.vertices = r.frame->vertices;
      keep_out_.surfaces->store(muscle_, std::make_shared<const geometry::AabbTree>(now));
    }
    for (const auto& v : job.variations) {
      const auto plus = surface(v.motions[0], v.lines[0]), minus = surface(v.motions[1], v.lines[1]);
      r.derivative_coordinates.push_back(v.coordinate);
      r.derivatives.emplace_back((plus.vertices - minus.vertices) / (2 * v.step));
    }
  } catch (const std::exception& e) {
    r.error = "muscle " + r.muscle + " frame " + std::to_string(job.frame_index) + ": " + e.what();
  }
  return r;
}

DeformationFrame MuscleWorker::surface(const std::vector<model::Pose>& motions,
                                       const std::vector<std::vector<Eigen::Vector3d>>& lines) const {
  std::vector<BoneObstacle> obstacles;
  for (const auto& b : bones_) obstacles.push_back({b.tree.get(), motions[b.region], b.clearance});
  std::vector<std::shared_ptr<const geometry::AabbTree>> neighbours;  // alive for the call
  for (const size_t k : keep_out_.neighbours)
    if (auto tree = keep_out_.surfaces->latest(k)) {
      obstacles.push_back({tree.get(), {}});
      neighbours.push_back(std::move(tree));
    }
  return deformer_->deform(lines, motions[origin_], motions[insertion_], obstacles);
}

}  // namespace msk::wrapping
