#include <model/patient_model.hpp>

#include <algorithm>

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

}  // namespace msk::model
