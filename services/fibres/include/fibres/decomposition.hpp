#pragma once
/// \file Decomposition of a closed muscle surface into N fibres of M straight segments (seed
/// 001, after Kohout et al.): the origin and insertion areas projected onto the surface, the
/// harmonic field between them, M+1 isoline contours, a fibre template sliced into M+1
/// sections each mapped onto its contour with mean value coordinates, the fibre ends moved
/// onto the attachment areas, and a smoothing pass.
#include <fibres/decomposition_basis.hpp>
#include <fibres/fibre_template.hpp>
#include <fibres/surface_binding.hpp>

#include <geometry/triangle_mesh.hpp>
#include <model/patient_model.hpp>

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace msk::fibres {

/// Settings of a decomposition.
struct DecompositionOptions {
  int fibres = 100;   ///< N, in [1, 100000]
  int segments = 15;  ///< M, in [1, 10000]
  TemplateKind kind = TemplateKind::parallel;
  TemplateOptions template_options{};
  double attachment_radius_m = 0.005;  ///< surface vertices this close to an area point are in it
  int contour_samples = 64;            ///< points per contour for the mapping (multiple of 4)
  int smoothing_iterations = 2;        ///< (¼, ½, ¼) passes between the end contours
};

/// One fibre: M+1 points from the origin area to the insertion area (m) and its length.
struct Fibre {
  std::vector<Eigen::Vector3d> points;
  double length_m = 0;
};

/// The fibres of one muscle and what the decomposition met on the way.
struct FibreSet {
  std::vector<Fibre> fibres;
  int segments = 0;
  int origin_vertices = 0, insertion_vertices = 0;  ///< surface vertices of each area
  /// Levels whose isoline had several loops (the longest is used).
  int multi_loop_levels = 0;
  double seconds = 0;  ///< wall time of decompose()
  /// The fibres' binding to the surface, for the embedded mode (re-evaluation on a deformed
  /// copy of the surface); binding.evaluate(muscle.vertices) reproduces `fibres`.
  SurfaceBinding binding;
};

/// Decomposes `muscle` (closed, outward oriented, m) with its origin and insertion attachment
/// areas (landmark clouds on the bones, m): decompose(DecompositionBasis(muscle, origin_area,
/// insertion_area, options.attachment_radius_m), options), with the template's weights
/// computed on a second thread while the basis is built.
/// \throws std::invalid_argument naming the problem: an open or invalid mesh, an empty or
///   non-finite area, areas whose surface vertices overlap, N or M out of range, bad template
///   options, a level with no contour.
/// \throws std::runtime_error when the field cannot be solved.
FibreSet decompose(const geometry::TriangleMesh& muscle, const std::vector<model::Landmark>& origin_area,
                   const std::vector<model::Landmark>& insertion_area, const DecompositionOptions& options = {});

/// As the one-off form above, and leaves the basis it built in `kept` (replacing what `kept`
/// held), so a caller can decompose the same surface and areas again from it (decompose(*kept,
/// …)) after checking kept->built_from(…). `kept` is left as it was when this throws.
/// \throws what the one-off form throws.
FibreSet decompose(const geometry::TriangleMesh& muscle, const std::vector<model::Landmark>& origin_area,
                   const std::vector<model::Landmark>& insertion_area, const DecompositionOptions& options,
                   std::shared_ptr<const DecompositionBasis>& kept);

/// Decomposes the basis's muscle with `options` (the per-surface work done once in the basis;
/// the result equals the one-off form's exactly). Several calls may share one basis
/// concurrently.
/// \throws std::invalid_argument when options.attachment_radius_m differs from the basis's,
///   N or M is out of range, the template options are bad, or a level has no contour.
FibreSet decompose(const DecompositionBasis& basis, const DecompositionOptions& options = {});

}  // namespace msk::fibres
