#pragma once
// Index lookups into a patient model's region list (the solvers work by index per frame).
#include <model/patient_model.hpp>

#include <string>

namespace msk::fusion::detail {

/// The index of region `name` in model.regions, or -1.
inline int region_index(const model::PatientModel& m, const std::string& name) {
  const auto i = m.region_index(name);
  return i ? static_cast<int>(*i) : -1;
}

}  // namespace msk::fusion::detail
