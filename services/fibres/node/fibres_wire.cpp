#include "fibres_wire.hpp"

#include <cmath>
#include <stdexcept>

namespace msk::fibres {

msk::wire::FibreSet to_wire(const FibreFrame& frame, const std::vector<float>& rest_lengths, const std::string& subject,
                            const std::string& muscle, const msk::wire::FrameHeader& header) {
  msk::wire::FibreSet out{.subject = subject,
                          .muscle = muscle,
                          .header = header,
                          .fibre_count = static_cast<uint32_t>(frame.fibres),
                          .segment_count = static_cast<uint32_t>(frame.segments)};
  // Column f·(M+1)+k of a column-major 3 × n matrix: its data is already fibre by fibre.
  const double* p = frame.points.data();
  out.points.assign(p, p + frame.points.size());
  out.lengths.assign(frame.lengths.begin(), frame.lengths.end());
  out.rest_lengths = rest_lengths;
  return out;
}

std::string describe(const msk::wire::DeformedMesh& sample) {
  return "muscle/mesh sample " + sample.muscle + " frame " + std::to_string(sample.header.frame_index);
}

void check_mesh_sample(const msk::wire::DeformedMesh& sample, Eigen::Index vertex_count) {
  if (sample.vertices.size() != static_cast<size_t>(3 * vertex_count))
    throw std::invalid_argument(describe(sample) + ": " + std::to_string(sample.vertices.size()) +
                                " coordinates, the muscle's mesh has " + std::to_string(vertex_count) + " vertices (" +
                                std::to_string(3 * vertex_count) + " coordinates)");
  for (size_t i = 0; i < sample.vertices.size(); ++i)
    if (!std::isfinite(sample.vertices[i]))
      throw std::invalid_argument(describe(sample) + ": vertex " + std::to_string(i / 3) + " is not finite");
  if (sample.vertex_derivatives.size() != sample.derivative_coordinates.size() * sample.vertices.size())
    throw std::invalid_argument(describe(sample) + ": " + std::to_string(sample.vertex_derivatives.size()) +
                                " derivative values for " + std::to_string(sample.derivative_coordinates.size()) +
                                " coordinates of " + std::to_string(vertex_count) + " vertices");
  for (size_t i = 0; i < sample.vertex_derivatives.size(); ++i)
    if (!std::isfinite(sample.vertex_derivatives[i]))
      throw std::invalid_argument(describe(sample) + ": the derivative along " +
                                  sample.derivative_coordinates[i / sample.vertices.size()] + " of vertex " +
                                  std::to_string((i % sample.vertices.size()) / 3) + " is not finite");
}

}  // namespace msk::fibres
