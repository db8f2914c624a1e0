#pragma once
/// \file Attachment areas projected onto a muscle surface (seed 001, "Muscle Geometry
/// Decomposition"): the landmark cloud of an area on its bone becomes a set of muscle vertices,
/// which the harmonic field then holds at its minimum (origin) or maximum (insertion).
#include <geometry/triangle_mesh.hpp>
#include <model/patient_model.hpp>

#include <Eigen/Core>

#include <vector>

namespace msk::fibres {

/// The vertices of `muscle` that stand for the attachment area `area` (seed 001: the area is
/// projected from the bone onto the muscle). Each area point is projected onto the surface as
/// its nearest vertex (within half an edge of the true closest point); the set is every vertex
/// within `radius_m` (m, Euclidean) of a projected point or of the area point itself, and the
/// nearest vertices. So an area lying off the surface (on the bone, millimetres or, for the
/// LHDL gluteus maximus' iliotibial insertion, 30 cm away) still maps to a patch of vertices,
/// and points a few millimetres off the surface give one contiguous patch rather than isolated
/// vertices (which would give the field's isolines near the attachments one small loop per
/// vertex). Only vertices some triangle uses are candidates. Sorted, unique.
/// O((V + A) log V + hits) with V vertices and A area points (a sweep along x).
/// \param muscle the muscle surface (m); its triangles need not form a closed surface here.
/// \param area attachment area points in the muscle's frame (m).
/// \param radius_m non-negative and finite; 0 keeps only the nearest vertices.
/// \throws std::invalid_argument naming the problem: `muscle` fails check() or no triangle uses
///   a vertex, `area` is empty, an area point is not finite (named by index and name), or the
///   radius is negative or not finite.
std::vector<Eigen::Index> attachment_vertices(const geometry::TriangleMesh& muscle,
                                              const std::vector<model::Landmark>& area, double radius_m = 0.005);

/// Checks that the origin and insertion vertex sets share no vertex (the field would be asked to
/// be 0 and 1 at once there). The sets need not be sorted.
/// \throws std::invalid_argument naming how many vertices they share and the first of them.
void check_attachments_disjoint(const std::vector<Eigen::Index>& origin, const std::vector<Eigen::Index>& insertion);

}  // namespace msk::fibres
