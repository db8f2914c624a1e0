#pragma once
// A joint sweep in embedded mode: at every pose the muscle's lines of action are wrapped, its
// surface deformed along them (wrapping::MuscleDeformer) and its fibres evaluated on the
// deformed surface (the decomposition's binding), so the fibres wrap as the surface does; each
// fibre's moment arm is -dl/dq by central differences of that whole chain along the coordinate
// (wrapping::MomentArmSolver::advance), at the pose itself, not by fitting the sweep; where the
// surface steps within the difference, the one-sided difference away from the step.
#include <fibres/decomposition.hpp>
#include <fibres/joint_sweep.hpp>

#include <model/patient_model.hpp>

#include <string>

namespace msk::fibres::sweep {

/// An embedded sweep, and how many of its fibre derivatives were one-sided.
struct EmbeddedSweep : MuscleSweep {
  /// Fibre-poses where the surface steps between q−h and q+h (the two one-sided differences
  /// disagree by more than 10 %): the moment arm there is the one-sided one away from the step.
  size_t steps = 0;
};

/// The sweep of muscle `muscle` (its decomposition `set`) through `poses`, moment arms about
/// `coordinate`.
/// \throws std::invalid_argument when the muscle has no surface in the model, the coordinate is
///   not one of a joint between two regions, or a pose's lines cannot be solved; as
///   wrapping::MuscleDeformer for a surface it cannot deform.
EmbeddedSweep embedded_sweep(const model::PatientModel& model, const model::Muscle& muscle, const FibreSet& set,
                             const SweepPoses& poses, const std::string& coordinate);

}  // namespace msk::fibres::sweep
