// Two-bone blending of fibre points (seed 001).
#include <fibres/kinematic.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace msk::fibres {

double blending_weight(double t, double a) {
  if (!std::isfinite(t) || !std::isfinite(a)) throw std::invalid_argument("blending_weight: t and a must be finite");
  // w(t) = 1 - t + a t (t - 1) stays in [0, 1] on [0, 1] exactly when |a| <= 1.
  if (std::abs(a) > 1)
    throw std::invalid_argument("blending_weight: a = " + std::to_string(a) + " puts the weight outside [0, 1]");
  return a * t * t - (a + 1) * t + 1;
}

double seed_blending_parameter(std::string_view muscle_name) {
  struct Entry {
    std::string_view prefix;
    double a;
  };
  static constexpr Entry table[] = {
      {"psoas", -0.042}, {"iliacus", -0.024}, {"gluteus_maximus", -0.042}, {"gluteus_medius", 0.0}};
  for (const auto& e : table)
    if (muscle_name.substr(0, e.prefix.size()) == e.prefix) return e.a;
  return 0.0;
}

KinematicFibres::KinematicFibres(FibreFrame rest, double a) : rest_(std::move(rest)), a_(a) {
  if (rest_.fibres < 1 || rest_.segments < 1) throw std::invalid_argument("KinematicFibres: the rest fibres are empty");
  if (rest_.points.cols() != static_cast<Eigen::Index>(rest_.fibres) * (rest_.segments + 1))
    throw std::invalid_argument("KinematicFibres: " + std::to_string(rest_.points.cols()) + " points for " +
                                std::to_string(rest_.fibres) + " fibres of " + std::to_string(rest_.segments) +
                                " segments");
  if (!rest_.points.allFinite()) throw std::invalid_argument("KinematicFibres: a rest fibre point is not finite");
  for (int k = 0; k <= rest_.segments; ++k)
    weights_.push_back(blending_weight(static_cast<double>(k) / rest_.segments, a_));
}

void KinematicFibres::evaluate(const model::Pose& origin_motion, const model::Pose& insertion_motion,
                               FibreFrame& out) const {
  out.fibres = rest_.fibres;
  out.segments = rest_.segments;
  out.points.resize(3, rest_.points.cols());
  const Eigen::Matrix3d ro = origin_motion.rotation.toRotationMatrix();
  const Eigen::Matrix3d ri = insertion_motion.rotation.toRotationMatrix();
  for (int f = 0; f < rest_.fibres; ++f)
    for (int k = 0; k <= rest_.segments; ++k) {
      const Eigen::Vector3d p = rest_.point(f, k);
      const double w = weights_[static_cast<size_t>(k)];
      out.point(f, k) = w * (ro * p + origin_motion.translation) + (1 - w) * (ri * p + insertion_motion.translation);
    }
  measure_lengths(out);
}

}  // namespace msk::fibres
