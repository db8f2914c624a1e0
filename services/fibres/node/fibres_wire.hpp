#pragma once
// The fibres node's samples: a muscle's fibres as a muscle/fibres FibreSet, and the checks a
// muscle/mesh sample must pass before its muscle's worker sees it.
#include <fibres/fibre_frame.hpp>

#include <wire/types.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace msk::fibres {

/// The muscle/fibres sample of `frame`: points fibre by fibre (N · (M + 1) · 3 floats, m,
/// model frame), lengths and `rest_lengths` (m), the header as given.
/// Precondition: frame.points has fibres · (segments + 1) columns and frame.lengths one value
/// per fibre.
msk::wire::FibreSet to_wire(const FibreFrame& frame, const std::vector<float>& rest_lengths, const std::string& subject,
                            const std::string& muscle, const msk::wire::FrameHeader& header);

/// "muscle/mesh sample <muscle> frame <index>", naming a sample in messages.
std::string describe(const msk::wire::DeformedMesh& sample);

/// Checks that `sample` holds `vertex_count` finite vertices (x y z each), and as many finite
/// derivative values as its derivative coordinates need.
/// \throws std::invalid_argument naming the sample and what is wrong (the coordinate count, the
///   first vertex that is not finite, the derivatives' count or first non-finite value).
void check_mesh_sample(const msk::wire::DeformedMesh& sample, Eigen::Index vertex_count);

}  // namespace msk::fibres
