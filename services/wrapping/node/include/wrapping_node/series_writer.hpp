#pragma once
// The deformed surfaces as a VTP series (one .pvd per muscle), written on a thread of its own.
// A file write takes longer than a muscle's deformation, and a worker writing it could not take
// its next frame (live, that frame would be superseded): the workers hand each surface over and
// go on, and every surface handed over is written, in order.
#include <wrapping_node/muscle_worker.hpp>

#include <io/vtp.hpp>
#include <model/patient_model.hpp>
#include <runtime/frame_mailbox.hpp>

#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace msk::wrapping {

class SeriesWriter {
 public:
  /// Writes into `dir` (created as needed) frames timed at `rate_hz`. Precondition: rate_hz > 0.
  SeriesWriter(std::filesystem::path dir, double rate_hz);
  /// Stops after the surface being written: finish() first writes everything queued.
  ~SeriesWriter();
  SeriesWriter(const SeriesWriter&) = delete;
  SeriesWriter& operator=(const SeriesWriter&) = delete;

  /// Queues r's surface (with its muscle's triangles from `model`) for writing; a result
  /// without a surface, or of a muscle the model does not have, is ignored. Waits only while
  /// the queue is full (the disk is behind). Thread-safe.
  void add(const MuscleResult& r, std::shared_ptr<const model::PatientModel> model);

  /// Waits until everything queued is written, then writes every series' .pvd.
  /// \throws io::IoError when a .pvd cannot be written.
  void finish();

  /// The error of the last file that could not be written (empty: none).
  std::string last_error() const;

 private:
  struct Surface {
    std::string muscle;
    uint64_t frame_index = 0;
    geometry::VertexMatrix vertices;
    std::shared_ptr<const model::PatientModel> model;  ///< keeps the triangles alive
    const geometry::TriangleMatrix* triangles = nullptr;
  };
  void run(const std::stop_token& stop);

  const double rate_hz_;
  io::PvdSeries series_;  ///< used by the writing thread only, and by finish() once it is idle
  runtime::FrameMailbox<Surface> queue_;
  mutable std::mutex error_mutex_;
  std::string last_error_;
  std::jthread thread_;  ///< last: it starts once the members it uses exist
};

}  // namespace msk::wrapping
