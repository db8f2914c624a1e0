// MuscleDeformer::deform: guidance from the current line frames, the gradient-domain solve by
// back-substitution, the exact volume line search, bone push-out passes and the diagnostics.
#include "deformation_impl.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace msk::wrapping {

using geometry::VertexMatrix;

namespace {

/// The signed distance of p from the bone, or nothing when p is certainly outside; what is
/// known is remembered. A point the bone's distance grid puts certainly outside needs no
/// query; one it puts certainly inside needs none either unless `exact` (a push-out target
/// needs its nearest point), and then no side test; for one in between, the grid's bounds
/// give the side unless the point lies nearer the surface than they can tell.
std::optional<geometry::SignedDistance> distance_from(const geometry::AabbTree& tree, detail::BoneMemory& known,
                                                      size_t vertex, const Eigen::Vector3d& p, bool exact) {
  known.point[vertex] = p;
  geometry::SignedDistance d;
  if (known.grid) {
    const auto bound = known.grid->bounds(p);
    if (bound.lower > 0) {
      known.value[vertex] = bound.lower;  // a lower bound serves the Lipschitz skip as well
      return std::nullopt;
    }
    if (bound.upper < 0) {
      if (exact) d.closest = tree.closest_point(p, known.triangle[vertex]);
      d.value = exact ? -d.closest.distance : bound.upper;
    } else {
      d = tree.signed_distance(p, bound.lower, bound.upper, known.triangle[vertex]);
    }
  } else {
    d = tree.signed_distance(p, known.triangle[vertex]);
  }
  known.value[vertex] = d.value;
  if (d.closest.triangle >= 0) known.triangle[vertex] = d.closest.triangle;
  return d;
}

/// A bone as a frame sees it: the map into its rest frame, its rest box there and that box
/// as it lies in the world now, so that a vertex outside it is passed over untransformed.
struct PlacedBone {
  Eigen::Matrix3d to_rest_rotation;
  Eigen::Vector3d to_rest_translation;
  Eigen::AlignedBox3d rest_box, world_box;

  explicit PlacedBone(const BoneObstacle& bone) : rest_box(bone.tree->bounds()) {
    const model::Pose inverse = bone.motion.inverse();
    to_rest_rotation = inverse.rotation.toRotationMatrix();
    to_rest_translation = inverse.translation;
    for (int corner = 0; corner < 8; ++corner)
      world_box.extend(bone.motion * rest_box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)));
  }
};

/// The bone containing vertex `vertex` at x (its index) and the pushed-out target, or -1;
/// what each query finds is remembered. `clearance`, when given, gets a lower bound of the
/// distance from x to every bone (0 when x is inside one): within the frame, while the vertex
/// stays nearer than that to x, it is outside every bone without another look.
int inside_bone(const Eigen::Vector3d& x, size_t vertex, std::span<const BoneObstacle> bones,
                const std::vector<PlacedBone>& placed, std::vector<detail::BoneMemory>& memory, double margin,
                Eigen::Vector3d* target, double* clearance = nullptr) {
  double least = std::numeric_limits<double>::infinity();
  const auto clear_by = [&](double c) { least = std::min(least, c); };
  for (size_t b = 0; b < bones.size(); ++b) {
    const PlacedBone& bone = placed[b];
    if (!bone.world_box.contains(x)) {  // the box holds the rest box's image
      if (clearance != nullptr) clear_by(bone.world_box.exteriorDistance(x));
      continue;
    }
    const Eigen::Vector3d p = bone.to_rest_rotation * x + bone.to_rest_translation;
    if (!bone.rest_box.contains(p)) {
      if (clearance != nullptr) clear_by(bone.rest_box.exteriorDistance(p));
      continue;
    }
    auto& known = memory[b];
    if (const double v = known.value[vertex]; v > 0) {
      if (const double moved2 = (p - known.point[vertex]).squaredNorm(); moved2 < v * v) {
        if (clearance != nullptr) clear_by(v - std::sqrt(moved2));
        continue;
      }
    }
    const auto d = distance_from(*bones[b].tree, known, vertex, p, target != nullptr);
    if (!d || !(d->value < 0)) {
      clear_by(std::max(known.value[vertex], 0.0));  // what was found at p itself
      continue;
    }
    if (target != nullptr) {
      const Eigen::Vector3d out = (d->closest.point - p) / d->closest.distance;
      *target = bones[b].motion * Eigen::Vector3d(d->closest.point + margin * out);
    }
    if (clearance != nullptr) *clearance = 0;
    return static_cast<int>(b);
  }
  if (clearance != nullptr) *clearance = least;
  return -1;
}

/// Seeds the memory of bones it does not hold from the rest clearances (or nothing known).
/// Only an obstacle given with clearances (a bone's rest tree, kept for the muscle's life) is
/// remembered from call to call: a neighbour's surface is a new tree every frame, which may
/// come at the address of the last one.
void seed_memory(std::vector<detail::BoneMemory>& memory, std::span<const BoneObstacle> bones,
                 const geometry::VertexMatrix& rest, double grid_m) {
  const auto nv = static_cast<size_t>(rest.rows());
  memory.resize(bones.size());
  for (size_t b = 0; b < bones.size(); ++b) {
    auto& known = memory[b];
    if (known.tree == bones[b].tree && known.point.size() == nv && !bones[b].clearance_m.empty()) continue;
    known.tree = bones[b].tree;
    known.grid.reset();
    if (grid_m > 0 && !bones[b].clearance_m.empty())
      known.grid = std::make_unique<geometry::DistanceGrid>(*bones[b].tree, grid_m);
    known.point.resize(nv);
    for (size_t i = 0; i < nv; ++i) known.point[i] = rest.row(static_cast<Eigen::Index>(i)).transpose();
    known.value.assign(nv, 0.0);
    known.triangle.assign(nv, -1);
    if (!bones[b].clearance_m.empty()) known.value.assign(bones[b].clearance_m.begin(), bones[b].clearance_m.end());
  }
}

/// \throws std::invalid_argument for a line count mismatch, a bad pose, tree or clearance.
void check_frame_inputs(size_t line_count, Eigen::Index vertices,
                        const std::vector<std::vector<Eigen::Vector3d>>& current_lines,
                        const model::Pose& origin_motion, const model::Pose& insertion_motion,
                        std::span<const BoneObstacle> bones) {
  if (current_lines.size() != line_count)
    throw std::invalid_argument(std::string("MuscleDeformer::deform: ") + std::to_string(current_lines.size()) +
                                " current lines for " + std::to_string(line_count) + " rest lines");
  detail::check_pose(origin_motion, "origin");
  detail::check_pose(insertion_motion, "insertion");
  for (size_t b = 0; b < bones.size(); ++b)
    if (bones[b].tree == nullptr || !bones[b].tree->closed())
      throw std::invalid_argument(std::string("MuscleDeformer::deform") + ": bone " + std::to_string(b) +
                                  (bones[b].tree == nullptr ? " has no tree" : " is not a closed surface"));
  for (size_t b = 0; b < bones.size(); ++b) {
    detail::check_pose(bones[b].motion, "bone");
    if (!bones[b].clearance_m.empty() && bones[b].clearance_m.size() != static_cast<size_t>(vertices))
      throw std::invalid_argument(std::string("MuscleDeformer::deform") + ": bone " + std::to_string(b) + " has " +
                                  std::to_string(bones[b].clearance_m.size()) + " clearances for " +
                                  std::to_string(vertices) + " vertices");
  }
}

}  // namespace

DeformationFrame MuscleDeformer::deform(const std::vector<std::vector<Eigen::Vector3d>>& current_lines,
                                        const model::Pose& origin_motion, const model::Pose& insertion_motion,
                                        std::span<const BoneObstacle> bones) const {
  const auto start = std::chrono::steady_clock::now();
  const Impl& m = *impl_;
  const auto& o = m.options;
  check_frame_inputs(m.lines.size(), m.n(), current_lines, origin_motion, insertion_motion, bones);
  // Every volume search first runs along the system's image of the volume gradient at the
  // guidance positions, solved with the right-hand side in one sweep of the factor, and masked
  // to the vertices free to move at that search. The push-outs move a small part of the
  // surface by millimetres, so that direction stays a smooth, volume-changing one through the
  // passes; the cubic search along it restores the volume exactly, and a search that leaves
  // the volume outside the tolerance is followed by one along the gradient at the new surface.
  const bool with_direction = o.preserve_volume;
  const auto [guided_normal, target, rhs, volume_gradient] =
      m.guidance(current_lines, origin_motion, insertion_motion, with_direction);
  const auto nv = static_cast<size_t>(m.n());

  DeformationFrame out;
  VertexMatrix x, first_direction;
  if (with_direction) {
    auto both = m.system->solve(rhs, volume_gradient);
    x = std::move(both[0]);
    first_direction = std::move(both[1]);
  } else {
    x = m.system->solve(rhs);
  }
  // The volume of x as the last restoration left it (every change to x is followed by one), so
  // that it is not summed again.
  std::optional<double> known_volume;
  const auto restore = [&](const Impl::PushOut* held) {
    if (!o.preserve_volume) return;
    const auto r = m.restore_volume(x, held, &first_direction);
    out.iterations += r.searches;
    known_volume = r.volume_m3;
  };
  restore(nullptr);
  // Detection and push-out passes: each pass finds the vertices inside a bone (their count is
  // penetrating_before on the first pass, penetrating_vertices on the last) and, when pushing
  // out, re-solves their neighbourhood with them pulled to targets outside.
  Impl::PushOut push;
  std::unique_lock memory_lock(m.memory_mutex, std::try_to_lock);
  std::vector<detail::BoneMemory> own_memory;
  auto& memory = memory_lock.owns_lock() ? m.memory : own_memory;
  std::vector<PlacedBone> placed;
  if (!bones.empty()) {
    push.slot.assign(nv, -1);
    seed_memory(memory, bones, m.rest, o.obstacle_grid_m);
    for (const auto& b : bones) placed.emplace_back(b);
  }
  // Per vertex: where it was last looked at this frame and its clearance from every bone
  // there; a vertex that has since moved less than that is still outside them all.
  std::vector<Eigen::Vector3d> looked_at(bones.empty() ? 0 : nv);
  std::vector<double> clear(bones.empty() ? 0 : nv, 0.0);
  const auto still_clear = [&](const VertexMatrix& v, size_t i) {
    const double c = clear[i];
    return c > 0 && (v.row(static_cast<Eigen::Index>(i)).transpose() - looked_at[i]).squaredNorm() < c * c;
  };
  const auto look = [&](const VertexMatrix& v, size_t i, double margin, Eigen::Vector3d* target) {
    looked_at[i] = v.row(static_cast<Eigen::Index>(i)).transpose();
    return inside_bone(looked_at[i], i, bones, placed, memory, margin, target, &clear[i]);
  };
  const auto count_inside = [&](const VertexMatrix& v) {
    int count = 0;
    for (size_t i = 0; i < nv; ++i)
      if (m.attachment[i] < 0 && !still_clear(v, i) && look(v, i, 0, nullptr) >= 0) ++count;
    return count;
  };
  for (int pass = 0; !bones.empty(); ++pass) {
    const bool resolve = o.bone_impenetrability && pass < o.collision_passes;
    int inside = 0;
    for (size_t i = 0; i < nv; ++i) {
      Eigen::Vector3d t;
      const auto row = static_cast<Eigen::Index>(i);
      if (m.attachment[i] >= 0 || still_clear(x, i) || look(x, i, o.collision_margin_m, resolve ? &t : nullptr) < 0)
        continue;
      ++inside;
      if (!resolve) continue;
      if (push.slot[i] < 0) {
        push.slot[i] = static_cast<int>(push.vertex.size());
        push.vertex.push_back(row);
        push.target.push_back(t);
      } else {
        push.target[static_cast<size_t>(push.slot[i])] = t;  // still inside: push from where it is now
      }
    }
    if (pass == 0) out.penetrating_before = inside;
    out.penetrating_vertices = inside;
    if (!resolve || inside == 0) break;
    m.solve_local(x, rhs, push);
    // Unfold what the push-out folded, then restore the volume once for both, before the next
    // pass pushes out what they moved back in.
    m.untangle(x, guided_normal, {});
    restore(&push);
    ++out.iterations;
  }

  auto folded_now = m.inverted(x, guided_normal);
  out.inverted_triangles_before = static_cast<int>(folded_now.size());
  out.inverted_triangles = out.inverted_triangles_before;
  if (out.inverted_triangles_before > 0) {
    // With impenetrability asked for, an untangling that moves vertices back into a bone is
    // undone: the push-out has priority over the folds.
    const VertexMatrix folded = x;
    const std::optional<double> folded_volume = known_volume;
    if (m.untangle(x, guided_normal, {}, std::move(folded_now))) {
      restore(&push);
      const int inside = bones.empty() ? -1 : count_inside(x);
      if (o.bone_impenetrability && inside > out.penetrating_vertices) {
        x = folded;
        known_volume = folded_volume;
      } else {
        out.penetrating_vertices = inside;
        out.inverted_triangles = static_cast<int>(m.inverted(x, guided_normal).size());
      }
    }
  }

  out.volume_m3 = known_volume ? *known_volume : detail::volume(x, m.triangles, x.colwise().mean().transpose());
  out.volume_error_percent = 100 * (out.volume_m3 - m.rest_volume) / m.rest_volume;
  for (size_t i = 0; i < nv; ++i)
    if (m.attachment[i] >= 0) {
      const auto r = static_cast<Eigen::Index>(i);
      out.attachment_drift_m = std::max(out.attachment_drift_m, (x.row(r) - target.row(r)).norm());
    }
  out.vertices = std::move(x);
  out.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace msk::wrapping
