#pragma once
// One muscle of one model revision decomposed into fibres once, and its fibres at any frame in
// either mode: embedded in the deformed surface, or by two-bone blending of the region motions.
#include <fibres_node/basis_cache.hpp>
#include <fibres_node/fibres_options.hpp>

#include <fibres/decomposition.hpp>
#include <fibres/fibre_frame.hpp>
#include <fibres/kinematic.hpp>

#include <model/patient_model.hpp>

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace msk::fibres {

/// The fibres' moment arms about coordinate `c` of `k` from their lengths at ±`step` along it:
/// out[f·k + c] = −(plus[f] − minus[f]) / (2 step), the layout of muscle/fibres' moment_arms.
/// Precondition: out holds plus.size() · k values; minus has plus's size.
void store_moment_arms(const std::vector<double>& plus, const std::vector<double>& minus, double step, size_t c,
                       size_t k, std::vector<float>& out);

class MuscleDecomposition {
 public:
  /// Decomposes muscle `muscle` (index into model.muscles) with decomposition_options(its
  /// muscle, options); takes ~10–40 ms for a phantom or LHDL muscle, so call it off the bus
  /// threads. Precondition: muscle < model.muscles.size().
  /// \throws std::invalid_argument naming the muscle when its mesh part or a region is not in
  ///   the model, a count is out of range, or decompose() refuses the surface or the areas;
  ///   std::runtime_error (named) when the harmonic field cannot be solved.
  /// With `cache`, the muscle's basis is taken from it when one was kept for exactly this rest
  /// surface, these areas and this attachment radius (the result equals a cold decomposition's
  /// exactly), and the basis built otherwise is stored there.
  MuscleDecomposition(const model::PatientModel& model, size_t muscle, const FibresNodeOptions& options,
                      BasisCache* cache = nullptr);

  /// Embedded mode: the fibres on the deformed surface `vertices` (x y z per vertex of the
  /// rest mesh, m, model frame, as muscle/mesh carries them), lengths measured. `out` is
  /// resized as needed, so a caller that keeps it allocates once.
  /// \throws std::invalid_argument when the vertex count differs from the rest mesh's, or a
  ///   coordinate or a resulting fibre point is not finite.
  void embedded(std::span<const float> vertices, FibreFrame& out);

  /// Embedded mode's moment arms: per fibre f and coordinate k (at f·coordinates + k), −dl/dq
  /// of the fibre's length on the surface `vertices` moved along its derivative `derivatives`
  /// (coordinate by coordinate, x y z per vertex, m per unit of the coordinate), by central
  /// differences of the binding at ±1e-4 of the coordinate (m).
  /// \throws std::invalid_argument when the sizes do not fit the rest mesh, or a value is not
  ///   finite.
  std::vector<float> embedded_moment_arms(std::span<const float> vertices, std::span<const float> derivatives,
                                          size_t coordinates);

  /// Kinematic mode: the rest fibres blended between the origin and insertion region motions
  /// (`motions`: one per model region, rest → current, as model::sample_motions gives them),
  /// lengths measured. `out` is resized as needed.
  /// \throws std::invalid_argument when motions has fewer entries than the model's regions,
  ///   or the origin or insertion motion is not finite (naming the region).
  void kinematic(const std::vector<model::Pose>& motions, FibreFrame& out) const;

  /// The muscle's name.
  const std::string& name() const { return name_; }
  /// The rest-pose fibres, lengths included.
  const FibreFrame& rest() const { return rest_; }
  /// The rest lengths as muscle/fibres carries them (m, float).
  const std::vector<float>& rest_lengths() const { return rest_lengths_; }
  /// Wall time of the decomposition (s).
  double seconds() const { return set_.seconds; }
  /// Levels whose isoline had several loops (the decomposition's own diagnostic).
  int multi_loop_levels() const { return set_.multi_loop_levels; }
  /// The per-surface part of the decomposition (kept in a BasisCache across revisions).
  const std::shared_ptr<const DecompositionBasis>& basis() const { return basis_; }
  /// Whether the basis came from the cache instead of being built for this decomposition.
  bool reused_basis() const { return reused_basis_; }
  /// Vertices of the rest mesh (what an embedded-mode surface must have).
  Eigen::Index vertex_count() const { return set_.binding.vertex_count(); }

 private:
  std::string name_;
  std::string origin_name_, insertion_name_;
  size_t origin_ = 0, insertion_ = 0;  ///< region indices
  std::shared_ptr<const DecompositionBasis> basis_;
  bool reused_basis_ = false;
  FibreSet set_;
  FibreFrame rest_;
  std::vector<float> rest_lengths_;
  KinematicFibres blending_;
  geometry::VertexMatrix surface_;  ///< the embedded mode's deformed surface in double
  FibreFrame moved_;                ///< the fibres on a surface moved along a derivative
};

}  // namespace msk::fibres
