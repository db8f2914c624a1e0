#pragma once
/// \file Fibre kinematics by two-bone blending (seed 001, "Fibre Kinematics"): every fibre
/// point follows a blend of its origin and insertion bones' motions,
///   V'_k = w(t) · M_origin · V_k + (1 − w(t)) · M_insertion · V_k,   t = k / M,
/// with the quadratic weight w(t) = a·t² − (a + 1)·t + 1 (w(0) = 1, w(1) = 0) and one
/// muscle-specific parameter a. It needs only the region poses, not the deformed surface.
#include <fibres/fibre_frame.hpp>

#include <model/patient_model.hpp>

#include <string_view>

namespace msk::fibres {

/// The origin bone's weight at relative position t ∈ [0, 1] along a fibre: a·t² − (a+1)·t + 1.
/// \throws std::invalid_argument when t or a is not finite, or when the weight leaves [0, 1]
///   on [0, 1] (|a| > 1).
double blending_weight(double t, double a);

/// Seed 001's per-muscle parameter a (psoas −0.042, iliacus −0.024, gluteus maximus −0.042,
/// gluteus medius 0), matched by the muscle name's prefix with any side suffix (_r, _l)
/// ignored; 0 (a linear blend) for any other muscle.
double seed_blending_parameter(std::string_view muscle_name);

/// Two-bone blending of one muscle's rest fibres. Valid once constructed.
class KinematicFibres {
 public:
  /// \param rest the rest-pose fibres (model frame, m), e.g. rest_frame(decompose(...)).
  /// \param a the quadratic weight's parameter, |a| <= 1.
  /// \throws std::invalid_argument when rest is empty or inconsistent, or a is out of range.
  KinematicFibres(FibreFrame rest, double a);

  /// The fibres when the origin bone has moved by `origin_motion` and the insertion bone by
  /// `insertion_motion` (each a rest-pose → current model-frame motion, as
  /// model::region_motions gives them), lengths measured. `out` is resized as needed, so a
  /// caller that keeps it allocates once.
  void evaluate(const model::Pose& origin_motion, const model::Pose& insertion_motion, FibreFrame& out) const;

  /// The rest fibres this object blends.
  const FibreFrame& rest() const { return rest_; }
  /// The parameter a.
  double parameter() const { return a_; }

 private:
  FibreFrame rest_;
  double a_;
  std::vector<double> weights_;  ///< w(k / M), k = 0..M
};

}  // namespace msk::fibres
