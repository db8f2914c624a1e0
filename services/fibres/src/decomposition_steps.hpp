#pragma once
// The decomposition's containment steps (private to the library): interior fibre points the
// mapping left outside the muscle held just inside it, and the smoothing kept inside.
#include <fibres/fibre_frame.hpp>
#include <fibres/surface_binding.hpp>
#include <fibres/surface_distance.hpp>

#include <geometry/triangle_mesh.hpp>

#include "binding_builder.hpp"

#include <vector>

namespace msk::fibres::detail {

/// Anchors every interior fibre point of `frame` that lies outside the muscle just inside the
/// surface at its nearest point: the largest of 1, 0.5, 0.25, 0.1 mm along the inward normal
/// that is inside. `clearance` gets each point's known distance inside the muscle (0 for the
/// anchored ones and the ends), for the smoothing's inside tests. The anchors come sorted by
/// column. The fibres are split in two fixed halves, one per thread.
std::vector<SurfaceAnchor> contain(const geometry::TriangleMesh& mesh, const FibreFrame& frame,
                                   const SurfaceDistance& distance, std::vector<double>& clearance);

/// `iterations` (¼, ½, ¼) passes over the points between the first and last contour points; a
/// point that smoothing would move out of the muscle stays where it was. Each pass's choices go
/// into the binding so a deformed frame replays them. `clearance` as contain() left it.
void smooth(FibreFrame& frame, int iterations, const SurfaceDistance& distance, std::vector<double> clearance,
            BindingBuilder& builder);

}  // namespace msk::fibres::detail
