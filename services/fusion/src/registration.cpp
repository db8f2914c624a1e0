#include <fusion/registration.hpp>

#include "model_index.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace msk::fusion {

using detail::region_index;

const char* to_string(PoseQuality q) {
  switch (q) {
    case PoseQuality::good:
      return "good";
    case PoseQuality::degraded:
      return "degraded";
    case PoseQuality::unsolved:
      return "unsolved";
  }
  return "?";
}

FrameRegistrar::FrameRegistrar(const model::PatientModel& model, const MarkerModel& markers,
                               std::span<const std::string> stream_markers, const RegistrationOptions& options)
    : options_(options), stream_size_(stream_markers.size()) {
  std::vector<Binding> bindings(model.regions.size());
  for (size_t i = 0; i < model.regions.size(); ++i) {
    const auto& r = model.regions[i];
    Binding& b = bindings[i];
    b.region = i;
    if (!r.parent.empty()) {
      b.parent = region_index(model, r.parent);
      if (b.parent < 0)
        throw std::invalid_argument("region " + r.name + ": parent " + r.parent + " is not in the model");
    }
    for (const auto& j : model.joints)
      if (j.child_region == r.name && j.parent_region == r.parent && !r.parent.empty()) {
        b.has_joint = true;
        b.joint_centre = j.centre;
      }
  }
  for (const auto& tr : markers.regions) {
    const int ri = region_index(model, tr.region);
    if (ri < 0) throw std::invalid_argument("marker model region " + tr.region + " is not in the model");
    Binding& b = bindings[static_cast<size_t>(ri)];
    for (const auto& m : tr.markers) {
      size_t k = 0;
      while (k < stream_markers.size() && stream_markers[k] != m.marker) ++k;
      if (k == stream_markers.size())
        throw std::invalid_argument("tracked marker " + m.marker + " (region " + tr.region + ") is not in the stream");
      b.stream_index.push_back(k);
      b.rest.push_back(m.rest_position);
      b.weight.push_back(m.weight);
    }
  }
  // Parents first: repeatedly take the regions whose parent is already placed.
  std::vector<bool> placed(bindings.size(), false);
  while (order_.size() < bindings.size()) {
    const size_t before = order_.size();
    for (auto& b : bindings)
      if (!placed[b.region] && (b.parent < 0 || placed[static_cast<size_t>(b.parent)])) {
        placed[b.region] = true;
        order_.push_back(b);
      }
    if (order_.size() == before) throw std::invalid_argument("the model's region parents form a cycle");
  }
  estimates_.resize(model.regions.size());
  for (size_t i = 0; i < model.regions.size(); ++i) estimates_[i].region = model.regions[i].name;
  previous_ = estimates_;
}

void FrameRegistrar::reset() {
  for (auto& e : previous_) e.motion = {};
}

const std::vector<RegionEstimate>& FrameRegistrar::solve(std::span<const Eigen::Vector3d> positions,
                                                         std::span<const uint8_t> valid) {
  if (positions.size() != stream_size_ || valid.size() != stream_size_)
    throw std::invalid_argument("registration: frame has " + std::to_string(positions.size()) + " positions and " +
                                std::to_string(valid.size()) + " flags, the stream has " +
                                std::to_string(stream_size_) + " markers");
  for (const Binding& b : order_) solve_region(b, positions, valid);
  previous_ = estimates_;
  return estimates_;
}

void FrameRegistrar::solve_region(const Binding& b, std::span<const Eigen::Vector3d> positions,
                                  std::span<const uint8_t> valid) {
  RegionEstimate& e = estimates_[b.region];
  e.used_joint_centre = false;
  e.markers_rejected = 0;
  rest_.clear();
  seen_.clear();
  w_.clear();
  source_.clear();
  for (size_t k = 0; k < b.stream_index.size(); ++k) {
    const Eigen::Vector3d& p = positions[b.stream_index[k]];
    if (valid[b.stream_index[k]] == 0 || !p.allFinite()) continue;
    rest_.push_back(b.rest[k]);
    seen_.push_back(p);
    w_.push_back(b.weight[k]);
    source_.push_back(static_cast<int>(k));
  }
  if (rest_.size() >= 3) {
    const RigidFit fit = fit_rigid(rest_, seen_, w_, options_.min_spread_m);
    if (fit.determined && fit.max_residual <= options_.outlier_threshold_m) {
      e.motion = fit.pose;
      e.residual_rms = fit.rms;
      e.markers_used = static_cast<uint32_t>(rest_.size());
      e.quality = PoseQuality::good;
      return;
    }
  }
  if (!robust_fit(b, e)) hold_previous(b, e);
}

bool FrameRegistrar::robust_fit(const Binding& b, RegionEstimate& e) {
  const size_t real = rest_.size();
  if (options_.joint_centre_fallback && b.has_joint &&
      estimates_[static_cast<size_t>(b.parent)].quality != PoseQuality::unsolved) {
    rest_.push_back(b.joint_centre);
    seen_.push_back(estimates_[static_cast<size_t>(b.parent)].motion * b.joint_centre);
    w_.push_back(options_.joint_centre_weight);
    source_.push_back(-1);
  }
  const size_t m = rest_.size();
  if (m < 3) return false;
  const double thr = options_.outlier_threshold_m;
  std::vector<double> residual(m);
  std::vector<double> w_in(m);
  auto count_inliers = [&](const model::Pose& pose, double& sq) {
    rigid_residuals(pose, rest_, seen_, residual);
    int n = 0;
    sq = 0;
    for (size_t i = 0; i < m; ++i)
      if (residual[i] <= thr) ++n, sq += residual[i] * residual[i];
    return n;
  };
  model::Pose best_pose;
  int best_n = 0;
  double best_sq = 0;
  if (static_cast<int>(m) <= options_.max_consensus_markers) {
    // Consensus over every triple: the pose most markers agree with wins.
    std::array<Eigen::Vector3d, 3> a, o;
    std::array<double, 3> w;
    for (size_t i = 0; i < m; ++i)
      for (size_t j = i + 1; j < m; ++j)
        for (size_t k = j + 1; k < m; ++k) {
          a = {rest_[i], rest_[j], rest_[k]};
          o = {seen_[i], seen_[j], seen_[k]};
          w = {w_[i], w_[j], w_[k]};
          const RigidFit f = fit_rigid(a, o, w, options_.min_spread_m);
          if (!f.determined || f.max_residual > thr) continue;
          double sq = 0;
          const int n = count_inliers(f.pose, sq);
          if (n > best_n || (n == best_n && sq < best_sq)) best_n = n, best_sq = sq, best_pose = f.pose;
        }
  } else {
    // Many markers: drop the worst one at a time until the rest agree.
    std::vector<double> wk = w_;
    for (size_t left = m; left >= 3; --left) {
      const RigidFit f = fit_rigid(rest_, seen_, wk, options_.min_spread_m);
      if (!f.determined) break;
      rigid_residuals(f.pose, rest_, seen_, residual);
      size_t worst = m;
      for (size_t i = 0; i < m; ++i)
        if (wk[i] > 0 && (worst == m || residual[i] > residual[worst])) worst = i;
      if (residual[worst] <= thr) {
        best_n = count_inliers(f.pose, best_sq), best_pose = f.pose;
        break;
      }
      wk[worst] = 0;
    }
  }
  if (best_n < 3) return false;
  // Refit on the consensus set, then once more on the set the refit agrees with.
  RigidFit fit;
  for (int pass = 0; pass < 2; ++pass) {
    double sq = 0;
    count_inliers(pass == 0 ? best_pose : fit.pose, sq);
    for (size_t i = 0; i < m; ++i) w_in[i] = residual[i] <= thr ? w_[i] : 0.0;
    fit = fit_rigid(rest_, seen_, w_in, options_.min_spread_m);
    if (!fit.determined) return false;
  }
  e.motion = fit.pose;
  e.residual_rms = fit.rms;
  e.markers_used = 0;
  for (size_t i = 0; i < m; ++i) {
    if (w_in[i] == 0) continue;
    if (source_[i] < 0)
      e.used_joint_centre = true;
    else
      ++e.markers_used;
  }
  e.markers_rejected = static_cast<uint32_t>(real) - e.markers_used;
  e.quality = PoseQuality::degraded;
  return true;
}

void FrameRegistrar::hold_previous(const Binding& b, RegionEstimate& e) {
  // Keep the last pose relative to the parent, so an unsolved child still follows its parent.
  const model::Pose last = previous_[b.region].motion;
  if (b.parent >= 0) {
    const size_t p = static_cast<size_t>(b.parent);
    e.motion = estimates_[p].motion * (previous_[p].motion.inverse() * last);
  } else {
    e.motion = last;
  }
  e.residual_rms = 0;
  e.markers_used = 0;
  e.markers_rejected = 0;
  for (const int s : source_) e.markers_rejected += s >= 0 ? 1u : 0u;
  e.quality = PoseQuality::unsolved;
}

}  // namespace msk::fusion
