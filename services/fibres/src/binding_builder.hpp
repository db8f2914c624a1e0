#pragma once
// Assembly of a SurfaceBinding by the decomposition (private to the library).
#include <fibres/surface_binding.hpp>

#include <utility>

namespace msk::fibres {

/// The frame (tangent, bitangent, normal as columns) of an end's vertex on a surface.
Eigen::Matrix3d vertex_frame(const geometry::VertexMatrix& vertices, const EndBinding& end);

/// One smoothing pass with fixed choices: point k of fibre f (2 <= k <= M − 2) becomes
/// ¼ q[k−1] + ½ q[k] + ¼ q[k+1] of the previous pass unless kept[f·(M+1)+k] != 0.
void replay_smoothing(FibreFrame& frame, const std::vector<char>& kept);

/// Fills a SurfaceBinding's parts in the decomposition's order.
class BindingBuilder {
 public:
  BindingBuilder(Eigen::Index vertex_count, int fibres, int segments) {
    b_.vertex_count_ = vertex_count;
    b_.fibres_ = fibres;
    b_.segments_ = segments;
  }
  /// The next section: samples (K × vertices) and fibre weights (fibres × K).
  void add_section(Eigen::SparseMatrix<double, Eigen::RowMajor> samples,
                   const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& weights) {
    b_.samples_.push_back(std::move(samples));
    b_.weights_.push_back(weights.cast<float>());
  }
  void set_ends(std::vector<EndBinding> origin, std::vector<EndBinding> insertion) {
    b_.origin_ends_ = std::move(origin);
    b_.insertion_ends_ = std::move(insertion);
  }
  void set_anchors(std::vector<SurfaceAnchor> anchors) { b_.anchors_ = std::move(anchors); }
  void add_smoothing_pass(std::vector<char> kept) { b_.smoothing_kept_.push_back(std::move(kept)); }
  const SurfaceBinding& binding() const { return b_; }
  SurfaceBinding take() { return std::move(b_); }

 private:
  SurfaceBinding b_;
};

}  // namespace msk::fibres
