#include <kinematics/forward.hpp>

namespace msk::kinematics {

void pose_at(const Multibody& mb, const Eigen::VectorXd& q, MultibodyPose& out) {
  const auto& bodies = mb.bodies();
  out.body.resize(bodies.size());
  out.axes.resize(bodies.size());
  for (size_t k = 0; k < bodies.size(); ++k) {
    const MultibodyBody& b = bodies[k];
    const Eigen::Isometry3d joint_parent =
        (b.parent < 0 ? Eigen::Isometry3d::Identity() : out.body[static_cast<size_t>(b.parent)]) * b.in_parent;
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    auto& axes = out.axes[k];
    axes.clear();
    // Rotations come first (Multibody orders them so); the pivot of each is where the
    // translations put the joint's child frame, filled in once p is known.
    for (const JointAxis& a : b.axes) {
      const double x = a.coordinate < 0 ? 0.0 : q[a.coordinate];
      const double v = a.function.value(x);
      if (a.coordinate >= 0 && !a.function.is_constant())
        axes.push_back({.direction = joint_parent.linear() * (a.rotation ? r * a.direction : a.direction),
                        .rate = a.function.derivative(x),
                        .coordinate = a.coordinate,
                        .rotation = a.rotation});
      if (a.rotation)
        r = r * Eigen::AngleAxisd(v, a.direction).toRotationMatrix();
      else
        p += v * a.direction;
    }
    const Eigen::Vector3d pivot = joint_parent * p;
    for (auto& a : axes) a.pivot = pivot;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = r;
    t.translation() = p;
    out.body[k] = joint_parent * t * b.child_inverse;
  }
}

Eigen::Vector3d point_position(const MultibodyPose& pose, int body, const Eigen::Vector3d& location) {
  return body < 0 ? location : pose.body[static_cast<size_t>(body)] * location;
}

void point_jacobian(const Multibody& mb, const MultibodyPose& pose, int body, const Eigen::Vector3d& x,
                    Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> jacobian) {
  jacobian.setZero();
  for (int k = body; k >= 0; k = mb.bodies()[static_cast<size_t>(k)].parent)
    for (const AxisAtPose& a : pose.axes[static_cast<size_t>(k)])
      jacobian.col(a.coordinate) += a.rate * (a.rotation ? a.direction.cross(x - a.pivot) : a.direction);
}

}  // namespace msk::kinematics
