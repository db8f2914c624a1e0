#pragma once
/// \file Closed, outward-oriented triangle meshes of simple solids (the phantom's bones and
/// muscles, test fixtures).
#include <geometry/triangle_mesh.hpp>

#include <Eigen/Core>

#include <vector>

namespace msk::model {

/// One ring of a surface of revolution: at `axial` (0 = start pole, 1 = end pole) with `radius`.
struct ProfileRing {
  double axial;
  double radius;
};

/// A closed surface of revolution about the segment start -> end, poles at both ends.
/// Preconditions: start != end, rings strictly inside (0, 1) in increasing order, radii > 0,
/// segments >= 3. \throws std::invalid_argument otherwise.
geometry::TriangleMesh revolution_mesh(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                                       const std::vector<ProfileRing>& rings, int segments);

/// An ellipsoid with semi-axes `radii` along x, y, z, centred at `centre`.
geometry::TriangleMesh ellipsoid_mesh(const Eigen::Vector3d& centre, const Eigen::Vector3d& radii, int rings,
                                      int segments);

/// A sphere-capped cylinder (capsule) whose cap centres are `a` and `b`.
geometry::TriangleMesh capsule_mesh(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, int cap_rings,
                                    int body_rings, int segments);

/// A spindle (fusiform muscle belly) tapering to points at `origin` and `insertion`,
/// widest (`max_radius`) in the middle.
geometry::TriangleMesh spindle_mesh(const Eigen::Vector3d& origin, const Eigen::Vector3d& insertion, double max_radius,
                                    int rings, int segments);

/// Two unit vectors (u, v) with u x v = w for the unit vector w.
void orthonormal_basis(const Eigen::Vector3d& w, Eigen::Vector3d& u, Eigen::Vector3d& v);

}  // namespace msk::model
