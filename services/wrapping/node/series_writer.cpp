#include <wrapping_node/series_writer.hpp>

#include <runtime/worker_priority.hpp>

#include <chrono>
#include <exception>

namespace msk::wrapping {
namespace {
// Surfaces queued before a worker handing one over waits: a third of a second of four muscles at
// 200 Hz (about 46 MB of LHDL surfaces), so a slow moment of the disk does not reach the workers.
constexpr size_t kQueuedSurfaces = 256;
}  // namespace

SeriesWriter::SeriesWriter(std::filesystem::path dir, double rate_hz)
    : rate_hz_(rate_hz),
      series_(std::move(dir)),
      queue_(kQueuedSurfaces),
      thread_([this](const std::stop_token& stop) { run(stop); }) {}

SeriesWriter::~SeriesWriter() {
  queue_.close();
  thread_.request_stop();
}

void SeriesWriter::add(const MuscleResult& r, std::shared_ptr<const model::PatientModel> model) {
  if (!r.frame || !model) return;
  const auto* muscle = model->find_muscle(r.muscle);
  const auto* part = muscle ? model->find_mesh(muscle->mesh_part) : nullptr;
  if (!part) return;
  Surface s{.muscle = r.muscle,
            .frame_index = r.frame_index,
            .vertices = r.frame->vertices,
            .model = std::move(model),
            .triangles = &part->mesh.triangles};
  queue_.post(std::move(s));
}

void SeriesWriter::run(const std::stop_token& stop) {
  // Bulk output: it shares the workers' priority rather than taking the CPU from them.
  runtime::lower_worker_priority();
  while (queue_.wait(stop)) {
    const Surface s = queue_.take();
    try {
      const auto file = series_.add(s.muscle, s.frame_index, static_cast<double>(s.frame_index) / rate_hz_);
      io::write_vtp(file, {.mesh = {.vertices = s.vertices, .triangles = *s.triangles}});
    } catch (const std::exception& e) {
      std::lock_guard lock(error_mutex_);
      last_error_ = e.what();
    }
    queue_.finish();
  }
}

void SeriesWriter::finish() {
  while (!queue_.wait_idle(std::chrono::seconds(1))) {
  }
  series_.finish();
}

std::string SeriesWriter::last_error() const {
  std::lock_guard lock(error_mutex_);
  return last_error_;
}

}  // namespace msk::wrapping
