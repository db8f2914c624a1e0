// Seed 001 (Modenese & Kohout 2020) Table 2, "highly discretized muscles": the published
// moment arms of the LHDL hip muscles over the hip sweeps, for comparison with ours.
#include <fibres/joint_sweep.hpp>

namespace msk::fibres {

std::optional<MomentArmSummary> seed_table2(std::string_view muscle, std::string_view coordinate) {
  struct Row {
    std::string_view muscle, coordinate;
    MomentArmSummary cm;
  };
  static constexpr Row rows[] = {
      {"psoas", "hip_flexion", {0.9, 2.6, 1.9, 0.3}},
      {"iliacus", "hip_flexion", {1.3, 4.6, 3.0, 0.4}},
      {"gluteus_maximus", "hip_flexion", {-9.2, -1.9, -5.7, 0.9}},
      {"gluteus_medius", "hip_flexion", {-3.5, 1.5, -1.5, 0.3}},
      {"psoas", "hip_adduction", {0.5, 2.1, 1.4, 0.2}},
      {"iliacus", "hip_adduction", {-1.0, 1.6, 0.2, 0.2}},
      {"gluteus_maximus", "hip_adduction", {-6.8, 5.4, -0.6, 0.3}},
      {"gluteus_medius", "hip_adduction", {-7.5, -0.4, -5.1, 0.6}},
      {"psoas", "hip_rotation", {-0.5, 0.4, -0.1, 0.1}},
      {"iliacus", "hip_rotation", {-0.2, 0.9, 0.3, 0.1}},
      {"gluteus_maximus", "hip_rotation", {-3.9, 0.0, -2.3, 0.3}},
      {"gluteus_medius", "hip_rotation", {-3.5, 3.1, -0.4, 0.5}},
  };
  const auto base = [](std::string_view name) {
    for (const std::string_view side : {"_r", "_l"})
      if (name.size() > side.size() && name.substr(name.size() - side.size()) == side)
        return name.substr(0, name.size() - side.size());
    return name;
  };
  for (const auto& r : rows)
    if (base(muscle) == r.muscle && base(coordinate) == r.coordinate)
      return MomentArmSummary{r.cm.min / 100, r.cm.max / 100, r.cm.mean / 100, r.cm.sd / 100};
  return std::nullopt;
}

}  // namespace msk::fibres
