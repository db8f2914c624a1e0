#pragma once
// Internals of the muscle deformation: line frames and binding (deformation_lines.cpp), the
// volume and its cubic line search, triangle checks (deformation_volume.cpp).
#include <geometry/triangle_mesh.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace msk::wrapping::detail {

/// A resampled line with a rotation-minimising frame (columns: tangent, normal, binormal) at
/// each point and the arc-length fraction of each point.
struct FramedLine {
  std::vector<Eigen::Vector3d> points;
  std::vector<double> u;  ///< arc-length fraction in [0, 1]
  std::vector<Eigen::Quaterniond> frames;
  double length = 0;
};

/// The rest line: an arbitrary initial normal, rotation-minimising frames by double reflection.
FramedLine rest_line(const std::vector<Eigen::Vector3d>& resampled);

/// The current line: the initial frame is the origin bone's rotation of the rest initial frame,
/// turned minimally onto the current tangent; the frames are propagated by double reflection
/// and the residual twist against the insertion bone's rotation of the rest end frame is spread
/// linearly in arc length. Identity rotations and the rest points give the rest frames.
FramedLine current_line(const std::vector<Eigen::Vector3d>& resampled, const FramedLine& rest,
                        const Eigen::Quaterniond& origin_rotation, const Eigen::Quaterniond& insertion_rotation);

/// Position and frame at arc-length fraction u (linear / slerp between samples).
void evaluate(const FramedLine& line, double u, Eigen::Vector3d& position, Eigen::Matrix3d& frame);

/// evaluate() for many parameters on one line: the slerp angle between consecutive frames is
/// found once per segment, so a parameter costs one sine and cosine. Valid while `line` lives.
class LineEvaluator {
 public:
  explicit LineEvaluator(const FramedLine& line);
  /// As evaluate(line, u, position, frame), equal to it up to rounding.
  void at(double u, Eigen::Vector3d& position, Eigen::Matrix3d& frame) const;

 private:
  struct Segment {
    double theta = 0;      ///< angle of the shorter arc between the end frames (0: lerp)
    double cot_theta = 0;  ///< cos θ / sin θ
    double inv_sin = 0;    ///< 1 / sin θ
    double sign = 1;       ///< −1 when the end quaternions lie in opposite hemispheres
  };
  const FramedLine* line_;
  std::vector<Segment> segments_;
};

/// Closest point of the polyline to x: its arc-length fraction and distance.
struct LineProjection {
  double u = 0;
  double distance = 0;
};
LineProjection project(const FramedLine& line, const Eigen::Vector3d& x);

/// Enclosed volume of (vertices, triangles) about `centre` (m³).
double volume(const geometry::VertexMatrix& x, const geometry::TriangleMatrix& t, const Eigen::Vector3d& centre);

/// The enclosed volume about `centre` (m³), and into `gradient` ∂V/∂x: per vertex the sum of
/// (b − a) × (c − a) / 6 over its triangles; one pass over the triangles.
double volume_and_gradient(const geometry::VertexMatrix& x, const geometry::TriangleMatrix& t,
                           const Eigen::Vector3d& centre, geometry::VertexMatrix& gradient);

/// Coefficients c0..c3 of V(x + λ d) = c0 + c1 λ + c2 λ² + c3 λ³.
std::array<double, 4> volume_cubic(const geometry::VertexMatrix& x, const geometry::VertexMatrix& d,
                                   const geometry::TriangleMatrix& t);

/// The real root of c0 + c1 λ + c2 λ² + c3 λ³ = 0 closest to 0 (NaN when there is none).
double cubic_root_nearest_zero(const std::array<double, 4>& c);

/// Unit outward normal of every triangle (zero for a degenerate one).
std::vector<Eigen::Vector3d> triangle_normals(const geometry::VertexMatrix& x, const geometry::TriangleMatrix& t);

}  // namespace msk::wrapping::detail
