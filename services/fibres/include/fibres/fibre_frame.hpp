#pragma once
/// \file The fibres of one muscle at one frame: N fibres of M + 1 points each, and their lengths.
#include <Eigen/Core>

#include <vector>

namespace msk::fibres {

struct FibreSet;

/// N fibres × (M + 1) points in the model frame (m), fibre by fibre: column f·(M+1) + k is point
/// k of fibre f (k = 0 on the origin area, k = M on the insertion area), as the muscle/fibres
/// topic carries them.
struct FibreFrame {
  int fibres = 0;
  int segments = 0;
  Eigen::Matrix3Xd points;
  std::vector<double> lengths;  ///< one per fibre (m), filled by measure_lengths()

  /// Point k of fibre f. Precondition: f < fibres, k <= segments.
  auto point(int f, int k) { return points.col(static_cast<Eigen::Index>(f) * (segments + 1) + k); }
  auto point(int f, int k) const { return points.col(static_cast<Eigen::Index>(f) * (segments + 1) + k); }
};

/// Sets frame.lengths to each fibre's polyline length (m).
/// Precondition: points has fibres · (segments + 1) columns.
void measure_lengths(FibreFrame& frame);

/// The rest-pose fibres of a decomposition as a frame (lengths included).
FibreFrame rest_frame(const FibreSet& set);

}  // namespace msk::fibres
