#pragma once
/// \file The embedded mode of the fibres (seed 000 §5): every fibre point is bound to the
/// rest-pose muscle surface by the decomposition's own construction, so on a deformed copy of
/// the surface (same triangles, moved vertices) the fibres are re-evaluated without decomposing
/// again. A section's contour samples are fixed interpolations of mesh edges (where the
/// isoline crossed them, resampled by arc length), and its fibre points are fixed mean value
/// combinations of those samples; both are linear in the vertex positions, so a frame costs
/// one sparse product and one small dense product per section. Each fibre end is bound to its
/// nearest attachment vertex in that vertex's local frame, and the decomposition's smoothing is
/// replayed with the choices it made at rest. On the rest surface the binding reproduces the
/// decomposition exactly.
#include <fibres/fibre_frame.hpp>

#include <geometry/triangle_mesh.hpp>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <vector>

namespace msk::fibres {

/// One fibre end: a point held in the local frame of a surface vertex (its area-weighted
/// normal, and the direction to one neighbour made orthogonal to it).
struct EndBinding {
  Eigen::Index vertex = 0;
  Eigen::Index neighbour = 0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< (tangent, bitangent, normal) coordinates (m)
  std::vector<Eigen::Vector3i> ring;                 ///< the triangles around `vertex` (for its normal)
};

/// A fibre point that the mapping put outside the muscle, held instead just inside the surface:
/// at a fixed barycentric point of a surface triangle, `depth` along the triangle's inward
/// normal.
struct SurfaceAnchor {
  Eigen::Index column = 0;  ///< the point's column in the frame (f·(M+1) + k)
  Eigen::Vector3i triangle = Eigen::Vector3i::Zero();
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  double depth = 0;  ///< m
};

/// The binding of one muscle's fibres to its surface. Built by decompose(); copyable.
class SurfaceBinding {
 public:
  SurfaceBinding() = default;

  /// The fibres on a deformed copy of the rest surface, lengths measured; `out` is resized as
  /// needed. `vertices` holds the deformed positions (m), row v for vertex v of the rest mesh.
  /// \throws std::invalid_argument when the vertex count differs from the rest mesh's or the
  ///   binding is empty (default constructed).
  void evaluate(const geometry::VertexMatrix& vertices, FibreFrame& out) const;

  /// The rest mesh's vertex count.
  Eigen::Index vertex_count() const { return vertex_count_; }
  int fibres() const { return fibres_; }
  int segments() const { return segments_; }
  /// Fibre points held just inside the surface because the mapping put them outside.
  size_t anchored_points() const { return anchors_.size(); }
  /// Stored coefficients (the sparse samples' non-zeros plus the dense weights).
  size_t coefficient_count() const;

 private:
  friend class BindingBuilder;
  Eigen::Index vertex_count_ = 0;
  int fibres_ = 0, segments_ = 0;
  /// Per section k (0..M): contour samples as combinations of vertices, and fibre points as
  /// combinations of samples (fibres × samples).
  std::vector<Eigen::SparseMatrix<double, Eigen::RowMajor>> samples_;
  /// Row-major so that each fibre point's weights are contiguous for the lazy product per frame;
  /// single precision, which halves its cost (a point moves by under 0.1 µm; the wire carries
  /// floats anyway).
  std::vector<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> weights_;
  std::vector<EndBinding> origin_ends_, insertion_ends_;  ///< one per fibre
  std::vector<SurfaceAnchor> anchors_;                    ///< applied after the mapping
  /// smoothing_kept_[pass][f·(M+1)+k] != 0: the pass left that point where it was.
  std::vector<std::vector<char>> smoothing_kept_;
};

}  // namespace msk::fibres
