// Hip joint centre regressions from the pelvis markers (see scaling/patient_landmarks.hpp).
//
// Frame: the ISB pelvis frame (Wu et al. 2002), which is the frame both regressions are
// expressed in: origin at mid-ASIS, z from the left to the right ASIS, x anterior (in the plane
// of the ASIS and mid-PSIS, perpendicular to z), y = z × x superior. The equations below give the
// RIGHT hip (z > 0); the left hip is its mirror image, z negated.
//
// Harrington et al. 2007 (J Biomech 40:595–602), widths and depths in mm:
//   x = −0.24 PD − 9.9,  y = −0.30 PW − 10.9,  z = 0.33 PW + 7.3
// with PW the inter-ASIS distance and PD the distance between mid-ASIS and mid-PSIS (Euclidean,
// as in the paper, not its projection on x).
// Bell et al. 1990 (J Biomech 23:617–621), fractions of PW:
//   x = −0.19 PW,  y = −0.30 PW,  z = 0.36 PW.
// Both are therefore posterior (x < 0), inferior (y < 0) and lateral (|z| > PW/4) of mid-ASIS.
#include <scaling/patient_landmarks.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>

namespace msk::scaling {

namespace {

// Relative tolerance for coincident or collinear markers (fraction of the pelvic width).
constexpr double kDegenerate = 1e-6;

[[noreturn]] void fail(const std::string& reason) { throw std::invalid_argument("regression_hip_centre: " + reason); }

struct PelvisFrame {
  Eigen::Vector3d origin;
  Eigen::Matrix3d axes;  ///< columns x (anterior), y (superior), z (right), in patient space
  double width_m = 0;    ///< PW
  double depth_m = 0;    ///< PD
};

PelvisFrame pelvis_frame(const Eigen::Vector3d& r_asis, const Eigen::Vector3d& l_asis, const Eigen::Vector3d& r_psis,
                         const Eigen::Vector3d& l_psis) {
  if (!r_asis.allFinite() || !l_asis.allFinite() || !r_psis.allFinite() || !l_psis.allFinite())
    fail("non-finite marker position");
  PelvisFrame f;
  f.origin = (r_asis + l_asis) / 2;
  const Eigen::Vector3d mid_psis = (r_psis + l_psis) / 2;
  f.width_m = (r_asis - l_asis).norm();
  if (!(f.width_m > 0)) fail("the two ASIS markers coincide");
  // Two PSIS markers on one spot are one marker mapped twice, not a pelvis.
  if ((r_psis - l_psis).norm() < kDegenerate * f.width_m) fail("the two PSIS markers coincide");
  const Eigen::Vector3d z = (r_asis - l_asis) / f.width_m;
  const Eigen::Vector3d forward = f.origin - mid_psis;
  f.depth_m = forward.norm();
  const Eigen::Vector3d x = forward - forward.dot(z) * z;
  if (x.norm() < kDegenerate * f.width_m) fail("mid-PSIS lies on the ASIS line: no pelvis plane");
  f.axes.col(0) = x.normalized();
  f.axes.col(2) = z;
  f.axes.col(1) = z.cross(f.axes.col(0));
  return f;
}

// The right hip centre in the pelvis frame, mm.
Eigen::Vector3d right_hip_local_mm(double pw_mm, double pd_mm, HipRegression method) {
  switch (method) {
    case HipRegression::harrington2007:
      return {-0.24 * pd_mm - 9.9, -0.30 * pw_mm - 10.9, 0.33 * pw_mm + 7.3};
    case HipRegression::bell1990:
      return {-0.19 * pw_mm, -0.30 * pw_mm, 0.36 * pw_mm};
  }
  fail("unknown regression method");
}

}  // namespace

Eigen::Vector3d regression_hip_centre(const Eigen::Vector3d& right_asis, const Eigen::Vector3d& left_asis,
                                      const Eigen::Vector3d& right_psis, const Eigen::Vector3d& left_psis,
                                      bool right_side, HipRegression method) {
  const PelvisFrame f = pelvis_frame(right_asis, left_asis, right_psis, left_psis);
  Eigen::Vector3d local_mm = right_hip_local_mm(f.width_m * 1000, f.depth_m * 1000, method);
  if (!right_side) local_mm.z() = -local_mm.z();
  return f.origin + f.axes * (local_mm / 1000);
}

}  // namespace msk::scaling
