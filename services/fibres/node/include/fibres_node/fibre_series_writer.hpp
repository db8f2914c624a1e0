#pragma once
// Every muscle's published fibres as a VTP polyline series for ParaView (fibres::FibreSeries per
// muscle): DIR/<muscle>/<frame>.vtp as the frames finish, DIR/<muscle>.pvd on finish().
#include <fibres_node/fibre_worker.hpp>

#include <fibres/export.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

namespace msk::fibres {

/// Thread-safe: the workers add their own muscles' frames at the same time.
class FibreSeriesWriter {
 public:
  /// \param dir the series folder (created by the first frame).
  /// \param rate_hz frames per second of the input, for the .pvd time steps (frame index /
  ///   rate, s). \throws std::invalid_argument when rate_hz is not positive and finite.
  FibreSeriesWriter(std::filesystem::path dir, double rate_hz);

  /// Writes the fibres of a finished frame (nothing for a result without fibres). The strain
  /// is measured against the rest lengths of the model revision the muscle's series started
  /// with; a muscle's frames of a later revision go to the series "<muscle>_revision<N>".
  /// \throws as FibreSeries::add (std::invalid_argument, io::IoError, filesystem_error).
  void add(const FibreResult& result);

  /// Writes (or rewrites) every series' .pvd; returns their paths, in name order.
  /// \throws io::IoError when one cannot be written.
  std::vector<std::filesystem::path> finish() const;

 private:
  struct Series {
    explicit Series(FibreSeries series) : files(std::move(series)) {}
    std::mutex mutex;  ///< one muscle's frames are written one at a time
    FibreSeries files;
  };
  /// The series of the result's muscle and revision, made on first use.
  Series& series_for(const FibreResult& result);

  std::filesystem::path dir_;
  double rate_hz_;
  mutable std::mutex mutex_;  ///< guards series_ (the map, not the series)
  std::map<std::string, std::unique_ptr<Series>> series_;
  std::map<std::string, uint32_t> first_revision_;  ///< per muscle
};

}  // namespace msk::fibres
