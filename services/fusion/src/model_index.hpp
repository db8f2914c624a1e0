#pragma once
// Index lookups into a patient model's region list (the solvers work by index per frame).
#include <model/patient_model.hpp>

#include <string>

namespace msk::fusion::detail {

/// The index of region `name` in model.regions, or -1.
inline int region_index(const model::PatientModel& m, const std::string& name) {
  for (size_t i = 0; i < m.regions.size(); ++i)
    if (m.regions[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace msk::fusion::detail
