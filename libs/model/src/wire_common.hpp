#pragma once
// Small conversions shared by the wire_*.cpp files.
#include <model/wire_conversion.hpp>

#include <string>
#include <vector>

namespace msk::model::detail {

inline msk::wire::Vec3 vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

inline Eigen::Vector3d vec(const msk::wire::Vec3& v, const std::string& where) {
  const Eigen::Vector3d out(v.x, v.y, v.z);
  if (!out.allFinite()) throw ModelError(where + ": non-finite coordinate");
  return out;
}

inline std::vector<msk::wire::Landmark> landmarks(const std::vector<Landmark>& in) {
  std::vector<msk::wire::Landmark> out;
  for (const auto& l : in) out.push_back({l.name, vec(l.position), l.motion_landmark});
  return out;
}

inline std::vector<Landmark> landmarks(const std::vector<msk::wire::Landmark>& in, const std::string& where) {
  std::vector<Landmark> out;
  for (const auto& l : in) out.push_back({l.name, vec(l.position, where + " landmark " + l.name), l.is_motion_landmark});
  return out;
}

}  // namespace msk::model::detail
