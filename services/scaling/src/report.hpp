#pragma once
// The scaling report: residuals, volume changes, penetrations and attachment drift.
#include "deformation.hpp"
#include "surface_set.hpp"

#include <scaling/scaling.hpp>

namespace msk::scaling::detail {

/// Measures `scaled` against `atlas` (whose surfaces `atlas_set` holds).
ScalingReport measure(const model::PatientModel& atlas, const model::PatientModel& scaled, const Targets& targets,
                      const Deformation& d, const SurfaceSet& atlas_set, double attachment_max_distance_m);

/// Peak resident set of this process (MB).
double peak_rss_mb();

}  // namespace msk::scaling::detail
