// Fibres as VTP polylines, one file per frame, and their .pvd series (see fibres/export.hpp).
#include <fibres/export.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace msk::fibres {

namespace {

void check_frame(const FibreFrame& frame) {
  const std::string where = "fibre_polylines: ";
  if (frame.fibres < 1 || frame.segments < 1)
    throw std::invalid_argument(where + "the frame has " + std::to_string(frame.fibres) + " fibres of " +
                                std::to_string(frame.segments) + " segments");
  if (frame.points.cols() != static_cast<Eigen::Index>(frame.fibres) * (frame.segments + 1))
    throw std::invalid_argument(where + std::to_string(frame.points.cols()) + " points for " +
                                std::to_string(frame.fibres) + " fibres of " + std::to_string(frame.segments) +
                                " segments");
  if (!frame.points.allFinite()) throw std::invalid_argument(where + "a fibre point is not finite");
  if (frame.lengths.size() != static_cast<std::size_t>(frame.fibres))
    throw std::invalid_argument(where + std::to_string(frame.lengths.size()) + " lengths for " +
                                std::to_string(frame.fibres) + " fibres (measure_lengths fills them)");
}

void check_rest_lengths(const std::vector<double>& rest, int fibres) {
  if (rest.empty()) return;
  if (rest.size() != static_cast<std::size_t>(fibres))
    throw std::invalid_argument("fibre_polylines: " + std::to_string(rest.size()) + " rest lengths for " +
                                std::to_string(fibres) + " fibres");
  for (std::size_t f = 0; f < rest.size(); ++f)
    if (!std::isfinite(rest[f]) || rest[f] <= 0)
      throw std::invalid_argument("fibre_polylines: the rest length of fibre " + std::to_string(f) +
                                  " is not positive and finite");
}

}  // namespace

io::PolyLines fibre_polylines(const FibreFrame& frame, const std::vector<double>& rest_lengths) {
  check_frame(frame);
  check_rest_lengths(rest_lengths, frame.fibres);
  io::PolyLines out;
  out.points = frame.points.transpose();
  io::DataArray fibre{.name = "fibre"}, t{.name = "t"};
  for (int f = 0; f < frame.fibres; ++f) {
    std::vector<int64_t> line;
    for (int k = 0; k <= frame.segments; ++k) {
      line.push_back(static_cast<int64_t>(f) * (frame.segments + 1) + k);
      fibre.values.push_back(f);
      t.values.push_back(static_cast<double>(k) / frame.segments);
    }
    out.lines.push_back(std::move(line));
  }
  out.point_data = {std::move(fibre), std::move(t)};
  out.cell_data.push_back({.name = "length_m", .values = frame.lengths});
  if (!rest_lengths.empty()) {
    io::DataArray strain{.name = "strain"};
    for (std::size_t f = 0; f < rest_lengths.size(); ++f)
      strain.values.push_back(frame.lengths[f] / rest_lengths[f] - 1);
    out.cell_data.push_back({.name = "rest_length_m", .values = rest_lengths});
    out.cell_data.push_back(std::move(strain));
  }
  return out;
}

void write_fibres_vtp(const std::filesystem::path& path, const FibreFrame& frame,
                      const std::vector<double>& rest_lengths, const io::VtpWriteOptions& options) {
  io::write_vtp_lines(path, fibre_polylines(frame, rest_lengths), options);
}

FibreSeries::FibreSeries(std::filesystem::path dir, std::string muscle, std::vector<double> rest_lengths)
    : dir_(std::move(dir)), muscle_(std::move(muscle)), rest_lengths_(std::move(rest_lengths)) {
  if (muscle_.empty()) throw std::invalid_argument("FibreSeries: the muscle name is empty");
}

void FibreSeries::add(uint64_t index, double time, const FibreFrame& frame) {
  const io::PolyLines lines = fibre_polylines(frame, rest_lengths_);  // refuses before anything is written
  const std::filesystem::path relative = std::filesystem::path(muscle_) / (std::to_string(index) + ".vtp");
  std::filesystem::create_directories(dir_ / muscle_);
  io::write_vtp_lines(dir_ / relative, lines);
  entries_.push_back({.timestep = time, .file = relative});
}

std::filesystem::path FibreSeries::finish() const {
  const std::filesystem::path pvd = dir_ / (muscle_ + ".pvd");
  io::write_pvd(pvd, entries_);
  return pvd;
}

}  // namespace msk::fibres
