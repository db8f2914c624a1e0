// Fibre frames: lengths, and the rest frame of a decomposition.
#include <fibres/decomposition.hpp>
#include <fibres/fibre_frame.hpp>

#include <stdexcept>

namespace msk::fibres {

void measure_lengths(FibreFrame& frame) {
  frame.lengths.assign(static_cast<size_t>(frame.fibres), 0.0);
  for (int f = 0; f < frame.fibres; ++f) {
    double length = 0;
    for (int k = 1; k <= frame.segments; ++k) length += (frame.point(f, k) - frame.point(f, k - 1)).norm();
    frame.lengths[static_cast<size_t>(f)] = length;
  }
}

FibreFrame rest_frame(const FibreSet& set) {
  FibreFrame out;
  out.fibres = static_cast<int>(set.fibres.size());
  out.segments = set.segments;
  out.points.resize(3, static_cast<Eigen::Index>(out.fibres) * (set.segments + 1));
  for (int f = 0; f < out.fibres; ++f) {
    const auto& points = set.fibres[static_cast<size_t>(f)].points;
    if (points.size() != static_cast<size_t>(set.segments) + 1)
      throw std::invalid_argument("rest_frame: fibre " + std::to_string(f) + " has " + std::to_string(points.size()) +
                                  " points for " + std::to_string(set.segments) + " segments");
    for (int k = 0; k <= set.segments; ++k) out.point(f, k) = points[static_cast<size_t>(k)];
  }
  measure_lengths(out);
  return out;
}

}  // namespace msk::fibres
