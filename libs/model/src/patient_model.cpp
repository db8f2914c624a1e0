#include <model/patient_model.hpp>

#include <algorithm>
#include <stdexcept>

namespace msk::model {
namespace {
template <class T>
const T* find_named(const std::vector<T>& items, const std::string& name) {
  auto it = std::find_if(items.begin(), items.end(), [&](const T& t) { return t.name == name; });
  return it == items.end() ? nullptr : &*it;
}
}  // namespace

const Region* PatientModel::find_region(const std::string& name) const { return find_named(regions, name); }
const MeshPart* PatientModel::find_mesh(const std::string& name) const { return find_named(meshes, name); }
const Muscle* PatientModel::find_muscle(const std::string& name) const { return find_named(muscles, name); }
const Joint* PatientModel::find_joint(const std::string& name) const { return find_named(joints, name); }

std::optional<size_t> PatientModel::region_index(const std::string& name) const {
  const Region* r = find_region(name);
  if (!r) return std::nullopt;
  return static_cast<size_t>(r - regions.data());
}

size_t PatientModel::required_region_index(const std::string& name, const std::string& user) const {
  if (const auto i = region_index(name)) return *i;
  throw std::invalid_argument(user + ": region " + name + " is not in the model");
}

}  // namespace msk::model
