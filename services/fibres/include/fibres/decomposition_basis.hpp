#pragma once
/// \file What every decomposition of one rest surface with one pair of attachment areas shares,
/// whatever its fibre count, segment count and template: the areas' surface vertices, the
/// harmonic field between them, the surface's isoline tracer and its signed distance. Built
/// once and kept, it makes further decompositions of the same muscle (another N × M or
/// template, a model revision that left this muscle's surface and areas as they were) cost
/// only their own contours, mapping and containment.
#include <fibres/isolines.hpp>
#include <fibres/surface_distance.hpp>

#include <geometry/triangle_mesh.hpp>
#include <model/patient_model.hpp>

#include <Eigen/Core>

#include <vector>

namespace msk::fibres {

/// The per-surface part of a decomposition (see the file comment). Immutable after
/// construction; several decompositions may use one basis concurrently.
class DecompositionBasis {
 public:
  /// Projects the areas onto `muscle` (attachment_vertices() with `attachment_radius_m`),
  /// solves the harmonic field between them, and builds the tracer and the signed distance
  /// (those two on a second thread while the field is solved). The mesh and areas are copied.
  /// \throws std::invalid_argument naming the problem: an invalid or open mesh, an empty or
  ///   non-finite area, a bad radius, areas whose surface vertices overlap (as decompose()).
  /// \throws std::runtime_error when the field cannot be solved.
  DecompositionBasis(const geometry::TriangleMesh& muscle, const std::vector<model::Landmark>& origin_area,
                     const std::vector<model::Landmark>& insertion_area, double attachment_radius_m = 0.005);

  /// Whether the basis was built from exactly these inputs (bitwise equal vertices, triangles,
  /// area points and radius): the test before reusing it for a muscle of a new model revision.
  bool built_from(const geometry::TriangleMesh& muscle, const std::vector<model::Landmark>& origin_area,
                  const std::vector<model::Landmark>& insertion_area, double attachment_radius_m) const;

  const geometry::TriangleMesh& mesh() const { return mesh_; }
  const std::vector<model::Landmark>& origin_area() const { return origin_area_; }
  const std::vector<model::Landmark>& insertion_area() const { return insertion_area_; }
  double attachment_radius_m() const { return radius_; }
  /// The areas' surface vertices (sorted, unique, disjoint).
  const std::vector<Eigen::Index>& origin_vertices() const { return origin_; }
  const std::vector<Eigen::Index>& insertion_vertices() const { return insertion_; }
  /// The harmonic field: 0 on the origin vertices, 1 on the insertion vertices.
  const Eigen::VectorXd& field() const { return field_; }
  const IsolineTracer& tracer() const { return tracer_; }
  const SurfaceDistance& distance() const { return distance_; }

 private:
  struct Parts;
  explicit DecompositionBasis(Parts&& parts);

  geometry::TriangleMesh mesh_;
  std::vector<model::Landmark> origin_area_, insertion_area_;
  double radius_;
  std::vector<Eigen::Index> origin_, insertion_;
  Eigen::VectorXd field_;
  IsolineTracer tracer_;
  SurfaceDistance distance_;
};

}  // namespace msk::fibres
