#pragma once
// The soft constraints of the Laplacian system (seed 000 §3): patient-landmark targets on
// the bones, muscle–bone attachments, and closest-point pairs between neighbouring surfaces.
#include "laplacian_solver.hpp"
#include "surface_set.hpp"
#include "targets.hpp"

#include <scaling/scaling.hpp>

#include <Eigen/Core>

#include <vector>

namespace msk::scaling::detail {

/// Each target's anchor on its region's bones goes where the target says (less the rest
/// offset carried by the local map). Targets of regions without bones are skipped.
std::vector<LinearConstraint> landmark_constraints(const SurfaceSet& set, const Targets& targets,
                                                   const LaplacianOptions& o);

/// For every attachment-area point of every muscle: the nearest muscle point keeps its rest
/// offset from the nearest point of the attachment bone.
std::vector<LinearConstraint> attachment_constraints(const SurfaceSet& set, const LaplacianOptions& o);

/// Vertices closer than o.surface_gap_m to another surface keep their offset from it (every
/// o.surface_stride-th such vertex): no new penetration, no floating apart.
std::vector<LinearConstraint> inter_surface_constraints(const SurfaceSet& set, const LaplacianOptions& o);

inline void append(std::vector<LinearConstraint>& into, std::vector<LinearConstraint>&& more) {
  into.insert(into.end(), more.begin(), more.end());
}

}  // namespace msk::scaling::detail
