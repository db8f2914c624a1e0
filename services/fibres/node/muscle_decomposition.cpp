#include <fibres_node/muscle_decomposition.hpp>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace msk::fibres {
namespace {

/// The muscle's decomposition under `o`: from the basis `cache` kept for this surface and these
/// areas when there is one (`basis` gets it, `reused` is set), else built and stored there.
FibreSet decompose_muscle(const model::PatientModel& m, const model::Muscle& muscle, const FibresNodeOptions& o,
                          BasisCache* cache, std::shared_ptr<const DecompositionBasis>& basis, bool& reused) {
  const model::MeshPart* part = m.find_mesh(muscle.mesh_part);
  if (!part)
    throw std::invalid_argument("muscle " + muscle.name + ": mesh part " + muscle.mesh_part + " is not in the model");
  const DecompositionOptions options = decomposition_options(muscle, o);
  try {
    if (cache)
      basis =
          cache->find(muscle.name, part->mesh, muscle.origin_area, muscle.insertion_area, options.attachment_radius_m);
    reused = basis != nullptr;
    if (reused) return decompose(*basis, options);
    auto set = decompose(part->mesh, muscle.origin_area, muscle.insertion_area, options, basis);
    if (cache) cache->store(muscle.name, basis);
    return set;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("muscle " + muscle.name + ": decomposition into " + std::to_string(options.fibres) +
                                " x " + std::to_string(options.segments) + " failed: " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("muscle " + muscle.name + ": decomposition failed: " + e.what());
  }
}

std::vector<float> as_floats(const std::vector<double>& values) { return {values.begin(), values.end()}; }

bool finite(const model::Pose& p) { return p.rotation.coeffs().allFinite() && p.translation.allFinite(); }

}  // namespace

MuscleDecomposition::MuscleDecomposition(const model::PatientModel& model, size_t muscle,
                                         const FibresNodeOptions& options, BasisCache* cache)
    : name_(model.muscles.at(muscle).name),
      origin_name_(model.muscles[muscle].origin_region),
      insertion_name_(model.muscles[muscle].insertion_region),
      origin_(model.required_region_index(origin_name_, "muscle " + name_)),
      insertion_(model.required_region_index(insertion_name_, "muscle " + name_)),
      set_(decompose_muscle(model, model.muscles[muscle], options, cache, basis_, reused_basis_)),
      rest_(rest_frame(set_)),
      rest_lengths_(as_floats(rest_.lengths)),
      blending_(rest_, seed_blending_parameter(name_)) {}

void MuscleDecomposition::embedded(std::span<const float> vertices, FibreFrame& out) {
  const Eigen::Index n = set_.binding.vertex_count();
  if (static_cast<Eigen::Index>(vertices.size()) != 3 * n)
    throw std::invalid_argument(std::to_string(vertices.size()) + " coordinates for the " + std::to_string(n) +
                                " vertices of the rest mesh");
  surface_.resize(n, 3);
  for (Eigen::Index v = 0; v < n; ++v)
    for (int k = 0; k < 3; ++k) surface_(v, k) = vertices[static_cast<size_t>(3 * v + k)];
  if (!surface_.allFinite()) throw std::invalid_argument("a vertex coordinate is not finite");
  set_.binding.evaluate(surface_, out);
  if (!out.points.allFinite()) throw std::invalid_argument("a fibre point is not finite on this surface");
}

std::vector<float> MuscleDecomposition::embedded_moment_arms(std::span<const float> vertices,
                                                             std::span<const float> derivatives, size_t coordinates) {
  const Eigen::Index n = set_.binding.vertex_count();
  if (static_cast<Eigen::Index>(vertices.size()) != 3 * n ||
      derivatives.size() != coordinates * static_cast<size_t>(3 * n))
    throw std::invalid_argument(std::to_string(derivatives.size()) + " surface derivative values for " +
                                std::to_string(coordinates) + " coordinates of the " + std::to_string(n) +
                                " vertices of the rest mesh");
  // The step is small against the derivative's curvature and large against float rounding.
  constexpr double h = 1e-4;
  const auto fibres = static_cast<size_t>(set_.binding.fibres());
  std::vector<float> out(fibres * coordinates);
  for (size_t k = 0; k < coordinates; ++k) {
    std::array<std::vector<double>, 2> lengths;
    for (int side = 0; side < 2; ++side) {
      const double s = side == 0 ? h : -h;
      surface_.resize(n, 3);
      for (Eigen::Index v = 0; v < n; ++v)
        for (int c = 0; c < 3; ++c) {
          const auto i = static_cast<size_t>(3 * v + c);
          surface_(v, c) = vertices[i] + s * derivatives[k * static_cast<size_t>(3 * n) + i];
        }
      if (!surface_.allFinite()) throw std::invalid_argument("a surface derivative is not finite");
      set_.binding.evaluate(surface_, moved_);
      lengths[size_t(side)] = moved_.lengths;
    }
    store_moment_arms(lengths[0], lengths[1], h, k, coordinates, out);
  }
  return out;
}

void store_moment_arms(const std::vector<double>& plus, const std::vector<double>& minus, double step, size_t c,
                       size_t k, std::vector<float>& out) {
  for (size_t f = 0; f < plus.size(); ++f) out[f * k + c] = static_cast<float>(-(plus[f] - minus[f]) / (2 * step));
}

void MuscleDecomposition::kinematic(const std::vector<model::Pose>& motions, FibreFrame& out) const {
  if (motions.size() <= std::max(origin_, insertion_))
    throw std::invalid_argument(std::to_string(motions.size()) + " region motions for the model's regions");
  for (const auto& [index, region] : {std::pair{origin_, &origin_name_}, std::pair{insertion_, &insertion_name_}})
    if (!finite(motions[index])) throw std::invalid_argument("the motion of region " + *region + " is not finite");
  blending_.evaluate(motions[origin_], motions[insertion_], out);
}

}  // namespace msk::fibres
