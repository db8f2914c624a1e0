#include <fusion/retargeting.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace msk::fusion {

int Skeleton::index(const std::string& name) const {
  for (size_t i = 0; i < points.size(); ++i)
    if (points[i] == name) return static_cast<int>(i);
  return -1;
}

std::vector<double> segment_lengths(const Skeleton& s, std::span<const Eigen::Vector3d> points) {
  std::vector<double> out(s.points.size(), 0.0);
  for (size_t i = 0; i < s.points.size(); ++i)
    if (s.parent[i] >= 0) out[i] = (points[i] - points[static_cast<size_t>(s.parent[i])]).norm();
  return out;
}

namespace {

Eigen::Vector3d point(const Eigen::VectorXd& x, size_t i) { return x.segment<3>(static_cast<Eigen::Index>(3 * i)); }

}  // namespace

MotionRetargeter::MotionRetargeter(Skeleton skeleton, RetargetingConstraints constraints,
                                   const RetargetingOptions& options)
    : skeleton_(std::move(skeleton)), options_(options) {
  const size_t n = skeleton_.points.size();
  if (skeleton_.parent.size() != n) throw std::invalid_argument("skeleton: one parent per point is needed");
  if (n == 0) throw std::invalid_argument("skeleton: no points");
  options_.up.normalize();
  std::vector<bool> placed(n, false);
  while (order_.size() < n) {
    const size_t before = order_.size();
    for (size_t i = 0; i < n; ++i) {
      const int p = skeleton_.parent[i];
      if (p >= static_cast<int>(n))
        throw std::invalid_argument("skeleton: parent of " + skeleton_.points[i] + " out of range");
      if (!placed[i] && (p < 0 || placed[static_cast<size_t>(p)]))
        placed[i] = true, order_.push_back(static_cast<int>(i));
    }
    if (order_.size() == before) throw std::invalid_argument("skeleton: the parents form a cycle");
  }
  set_constraints(std::move(constraints));
}

void MotionRetargeter::set_constraints(RetargetingConstraints c) {
  const size_t n = skeleton_.points.size();
  if (c.segment_lengths.size() != n)
    throw std::invalid_argument("retargeting: " + std::to_string(c.segment_lengths.size()) + " segment lengths for " +
                                std::to_string(n) + " skeleton points");
  for (size_t i = 0; i < n; ++i)
    if (skeleton_.parent[i] >= 0 && !(c.segment_lengths[i] > 0 && std::isfinite(c.segment_lengths[i])))
      throw std::invalid_argument("retargeting: segment to " + skeleton_.points[i] + " needs a positive length");
  for (const auto& f : c.feet)
    if (f.point < 0 || f.point >= static_cast<int>(n))
      throw std::invalid_argument("retargeting: foot point " + std::to_string(f.point) + " out of range");
  if (!(c.step_length_scale > 0) || !std::isfinite(c.step_length_scale))
    throw std::invalid_argument("retargeting: step length scale must be positive");
  // Feet that stay the same keep their latched footprints.
  if (c.feet.size() != constraints_.feet.size()) {
    contact_.assign(c.feet.size(), false);
    contact_target_.assign(c.feet.size(), Eigen::Vector3d::Zero());
  }
  constraints_ = std::move(c);
}

void MotionRetargeter::reset() {
  started_ = false;
  have_first_contact_ = false;
  contact_.assign(constraints_.feet.size(), false);
}

// Target over source leg length (root to the feet), or over all segments without feet.
static double height_ratio(const Skeleton& s, const RetargetingConstraints& c, std::span<const Eigen::Vector3d> src) {
  double target = 0, source = 0;
  auto chain = [&](int i) {
    for (; s.parent[static_cast<size_t>(i)] >= 0; i = s.parent[static_cast<size_t>(i)]) {
      target += c.segment_lengths[static_cast<size_t>(i)];
      source += (src[static_cast<size_t>(i)] - src[static_cast<size_t>(s.parent[static_cast<size_t>(i)])]).norm();
    }
  };
  if (!c.feet.empty()) {
    for (const auto& f : c.feet) chain(f.point);
  } else {
    for (size_t i = 0; i < s.points.size(); ++i)
      if (s.parent[i] >= 0) {
        target += c.segment_lengths[i];
        source += (src[i] - src[static_cast<size_t>(s.parent[i])]).norm();
      }
  }
  return source > 0 ? target / source : 1.0;
}

Eigen::VectorXd MotionRetargeter::reproportioned(std::span<const Eigen::Vector3d> src) const {
  const double ratio = height_ratio(skeleton_, constraints_, src);
  const Eigen::Vector3d& up = options_.up;
  const double s = constraints_.step_length_scale;
  Eigen::VectorXd d(static_cast<Eigen::Index>(3 * src.size()));
  for (const int i : order_) {
    const size_t k = static_cast<size_t>(i);
    const int p = skeleton_.parent[k];
    Eigen::Vector3d x;
    if (p < 0) {
      const double h = up.dot(src[k]) - options_.ground_height_m;
      Eigen::Vector3d horizontal = src[k] - up.dot(src[k]) * up;
      if (have_first_contact_) horizontal = first_contact_ + s * (horizontal - first_contact_);
      x = horizontal + (options_.ground_height_m + ratio * h) * up;
    } else {
      const Eigen::Vector3d seg = src[k] - src[static_cast<size_t>(p)];
      const Eigen::Vector3d dir = seg.norm() > 1e-12 ? Eigen::Vector3d(seg.normalized()) : Eigen::Vector3d(-up);
      x = point(d, static_cast<size_t>(p)) + constraints_.segment_lengths[k] * dir;
    }
    d.segment<3>(3 * i) = x;
  }
  return d;
}

void MotionRetargeter::detect_contacts(std::span<const Eigen::Vector3d> src, double dt_s) {
  const double ratio = height_ratio(skeleton_, constraints_, src);
  const Eigen::Vector3d& up = options_.up;
  for (size_t f = 0; f < constraints_.feet.size(); ++f) {
    const FootPoint& foot = constraints_.feet[f];
    const Eigen::Vector3d& p = src[static_cast<size_t>(foot.point)];
    const double height = up.dot(p) - options_.ground_height_m;
    const double speed = started_ && dt_s > 0 ? (p - source_prev_[static_cast<size_t>(foot.point)]).norm() / dt_s : 0.0;
    const bool down =
        constraints_.keep_foot_contacts && height < foot.contact_height_m && speed < foot.contact_speed_m_s;
    if (down && !contact_[f]) {
      // Touch-down: latch the footprint for the whole contact.
      const Eigen::Vector3d horizontal = p - up.dot(p) * up;
      if (!have_first_contact_) first_contact_ = horizontal, have_first_contact_ = true;
      const Eigen::Vector3d h = first_contact_ + constraints_.step_length_scale * (horizontal - first_contact_);
      contact_target_[f] = h + (options_.ground_height_m + ratio * height) * up;
    }
    contact_[f] = down;
  }
}

void MotionRetargeter::enforce_constraints() {
  const size_t n = skeleton_.points.size();
  int rows = 0;
  for (size_t i = 0; i < n; ++i) rows += skeleton_.parent[i] >= 0 ? 1 : 0;
  for (const bool c : contact_) rows += c ? 3 : 0;
  const Eigen::Index dim = static_cast<Eigen::Index>(3 * n);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(rows, dim);
  Eigen::VectorXd z(rows), hx(rows);
  const Eigen::VectorXd x0 = x_;
  const double r = options_.constraint_noise_m * options_.constraint_noise_m;
  Eigen::MatrixXd k;
  Eigen::VectorXd xi = x0;
  frame_.iterations = 0;
  for (int it = 0; it < options_.iterations; ++it) {
    Eigen::Index row = 0;
    for (size_t i = 0; i < n; ++i) {
      const int p = skeleton_.parent[i];
      if (p < 0) continue;
      const Eigen::Vector3d seg = point(xi, i) - point(xi, static_cast<size_t>(p));
      const double len = seg.norm();
      const Eigen::Vector3d u = len > 1e-12 ? Eigen::Vector3d(seg / len) : Eigen::Vector3d(-options_.up);
      h.row(row).setZero();
      h.block<1, 3>(row, static_cast<Eigen::Index>(3 * i)) = u.transpose();
      h.block<1, 3>(row, 3 * p) = -u.transpose();
      z(row) = constraints_.segment_lengths[i];
      hx(row++) = len;
    }
    for (size_t f = 0; f < contact_.size(); ++f) {
      if (!contact_[f]) continue;
      const Eigen::Index col = 3 * constraints_.feet[f].point;
      h.block(row, 0, 3, dim).setZero();
      h.block<3, 3>(row, col).setIdentity();
      z.segment<3>(row) = contact_target_[f];
      hx.segment<3>(row) = xi.segment<3>(col);
      row += 3;
    }
    // Iterated EKF (Gauss–Newton form): linearise at xi, update from the prior x0.
    const Eigen::VectorXd innovation = z - hx - h * (x0 - xi);
    const Eigen::MatrixXd s = h * p_ * h.transpose() + r * Eigen::MatrixXd::Identity(rows, rows);
    k = p_ * h.transpose() * s.ldlt().solve(Eigen::MatrixXd::Identity(rows, rows));
    const Eigen::VectorXd next = x0 + k * innovation;
    const double change = (next - xi).norm();
    xi = next;
    ++frame_.iterations;
    if (change < 1e-10) break;
  }
  x_ = xi;
  if (rows > 0) {
    p_ = (Eigen::MatrixXd::Identity(dim, dim) - k * h) * p_;
    p_ = 0.5 * (p_ + p_.transpose()).eval();
  }
}

const RetargetedFrame& MotionRetargeter::step(std::span<const Eigen::Vector3d> source, double dt_s) {
  const size_t n = skeleton_.points.size();
  if (source.size() != n)
    throw std::invalid_argument("retargeting: " + std::to_string(source.size()) + " source points for a skeleton of " +
                                std::to_string(n));
  for (size_t i = 0; i < n; ++i)
    if (!source[i].allFinite())
      throw std::invalid_argument("retargeting: source point " + skeleton_.points[i] + " is not finite");
  detect_contacts(source, dt_s);
  const Eigen::VectorXd d = reproportioned(source);
  const Eigen::Index dim = static_cast<Eigen::Index>(3 * n);
  const double rs = options_.source_noise_m * options_.source_noise_m;
  if (!started_) {
    x_ = d;
    p_ = rs * Eigen::MatrixXd::Identity(dim, dim);
    started_ = true;
  } else {
    // Predict with the source's displacement, then take in the re-proportioned source pose.
    x_ += d - prior_prev_;
    p_ += options_.process_noise_m * options_.process_noise_m * Eigen::MatrixXd::Identity(dim, dim);
    const Eigen::MatrixXd s = p_ + rs * Eigen::MatrixXd::Identity(dim, dim);
    const Eigen::MatrixXd k = s.ldlt().solve(p_).transpose();  // P S^-1 (both symmetric)
    x_ += k * (d - x_);
    p_ = (Eigen::MatrixXd::Identity(dim, dim) - k) * p_;
    p_ = 0.5 * (p_ + p_.transpose()).eval();
  }
  enforce_constraints();
  prior_prev_ = d;
  source_prev_.assign(source.begin(), source.end());

  frame_.points.resize(n);
  for (size_t i = 0; i < n; ++i) frame_.points[i] = point(x_, i);
  frame_.max_length_error_m = 0;
  for (size_t i = 0; i < n; ++i)
    if (skeleton_.parent[i] >= 0)
      frame_.max_length_error_m =
          std::max(frame_.max_length_error_m,
                   std::abs((frame_.points[i] - frame_.points[static_cast<size_t>(skeleton_.parent[i])]).norm() -
                            constraints_.segment_lengths[i]));
  frame_.in_contact = contact_;
  frame_.contact_targets = contact_target_;
  frame_.max_contact_error_m = 0;
  for (size_t f = 0; f < contact_.size(); ++f)
    if (contact_[f])
      frame_.max_contact_error_m =
          std::max(frame_.max_contact_error_m,
                   (frame_.points[static_cast<size_t>(constraints_.feet[f].point)] - contact_target_[f]).norm());
  return frame_;
}

}  // namespace msk::fusion
