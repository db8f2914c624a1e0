#include <fusion/model_skeleton.hpp>

#include "model_index.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace msk::fusion {

using detail::region_index;

std::vector<double> ModelSkeleton::rest_lengths() const { return segment_lengths(skeleton, rest); }

namespace {

int add_point(ModelSkeleton& s, std::string name, int parent, const Eigen::Vector3d& rest, int owner, int joint,
              int joint_parent = -1) {
  s.skeleton.points.push_back(std::move(name));
  s.skeleton.parent.push_back(parent);
  s.rest.push_back(rest);
  s.owner.push_back(owner);
  s.joint.push_back(joint);
  s.joint_parent.push_back(joint_parent);
  return static_cast<int>(s.rest.size()) - 1;
}

// The mean of `points` at >= 90 % of the largest distance from `from`.
Eigen::Vector3d farthest_mean(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& from) {
  double far = 0;
  for (const auto& p : points) far = std::max(far, (p - from).norm());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& p : points)
    if ((p - from).norm() >= 0.9 * far) sum += p, ++n;
  return sum / n;
}

// A leaf region's end point: the named landmarks, else the farthest of its landmarks, else of
// its bones' vertices; none when it has neither (an OpenSim body without markers or geometry).
std::optional<Eigen::Vector3d> end_point(const model::PatientModel& m, const model::Region& r,
                                         const Eigen::Vector3d& from, const ModelSkeletonOptions& o) {
  if (const auto it = o.end_landmarks.find(r.name); it != o.end_landmarks.end()) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& name : it->second) {
      const auto l =
          std::find_if(r.landmarks.begin(), r.landmarks.end(), [&](const auto& x) { return x.name == name; });
      if (l == r.landmarks.end())
        throw std::invalid_argument("skeleton: end landmark " + name + " is not on " + r.name);
      sum += l->position;
    }
    return sum / static_cast<double>(it->second.size());
  }
  std::vector<Eigen::Vector3d> points;
  for (const auto& l : r.landmarks) points.push_back(l.position);
  if (points.empty())
    for (const auto& part : m.meshes)
      if (part.kind == model::PartKind::bone && part.region == r.name)
        for (Eigen::Index v = 0; v < part.mesh.vertices.rows(); ++v)
          points.push_back(part.mesh.vertices.row(v).transpose());
  if (points.empty()) return std::nullopt;
  return farthest_mean(points, from);
}

// Adds the points of region `ri` below its proximal point `prox`, recursively.
void add_region(ModelSkeleton& s, const model::PatientModel& m, int ri, int prox, const ModelSkeletonOptions& o) {
  const auto& region = m.regions[static_cast<size_t>(ri)];
  s.proximal[static_cast<size_t>(ri)] = prox;
  bool has_child = false;
  for (size_t j = 0; j < m.joints.size(); ++j) {
    const auto& joint = m.joints[j];
    if (joint.parent_region != region.name) continue;
    const int child = region_index(m, joint.child_region);
    if (child < 0)
      throw std::invalid_argument("skeleton: joint " + joint.name + " child " + joint.child_region + " missing");
    const int p = add_point(s, joint.name, prox, joint.centre, child, static_cast<int>(j), ri);
    if (!has_child) s.distal[static_cast<size_t>(ri)] = p;
    has_child = true;
    add_region(s, m, child, p, o);
  }
  if (has_child) return;
  // A leaf with nothing to place its end on has no segment to retarget: it keeps its own motion.
  if (const auto end = end_point(m, region, s.rest[static_cast<size_t>(prox)], o))
    s.distal[static_cast<size_t>(ri)] = add_point(s, region.name + "_end", prox, *end, ri, -1);
}

}  // namespace

ModelSkeleton make_model_skeleton(const model::PatientModel& model, const ModelSkeletonOptions& options) {
  ModelSkeleton s;
  s.proximal.assign(model.regions.size(), -1);
  s.distal.assign(model.regions.size(), -1);
  for (size_t r = 0; r < model.regions.size(); ++r) {
    if (!model.regions[r].parent.empty()) continue;
    const auto& root = model.regions[r];
    if (root.landmarks.empty()) throw std::invalid_argument("skeleton: root region " + root.name + " has no landmarks");
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& l : root.landmarks) c += l.position;
    c /= static_cast<double>(root.landmarks.size());
    const int p = add_point(s, root.name, -1, c, static_cast<int>(r), -1);
    add_region(s, model, static_cast<int>(r), p, options);
  }
  return s;
}

std::vector<Eigen::Vector3d> skeleton_points(const ModelSkeleton& s, const std::vector<RegionEstimate>& regions) {
  std::vector<Eigen::Vector3d> out(s.rest.size());
  for (size_t i = 0; i < s.rest.size(); ++i) {
    const Eigen::Vector3d own = regions[static_cast<size_t>(s.owner[i])].motion * s.rest[i];
    if (s.joint[i] < 0) {
      out[i] = own;
      continue;
    }
    out[i] = 0.5 * (own + regions[static_cast<size_t>(s.joint_parent[i])].motion * s.rest[i]);
  }
  return out;
}

std::vector<model::Pose> region_motions_from_points(const ModelSkeleton& s, const std::vector<RegionEstimate>& regions,
                                                    const std::vector<Eigen::Vector3d>& points) {
  std::vector<model::Pose> out(regions.size());
  for (size_t r = 0; r < regions.size(); ++r) {
    const int a = s.proximal[r], b = s.distal[r];
    out[r] = regions[r].motion;
    if (a < 0 || b < 0) continue;
    const auto ua = static_cast<size_t>(a), ub = static_cast<size_t>(b);
    const Eigen::Vector3d registered = regions[r].motion.rotation * (s.rest[ub] - s.rest[ua]);
    const Eigen::Vector3d wanted = points[ub] - points[ua];
    const Eigen::Quaterniond swing = Eigen::Quaterniond::FromTwoVectors(registered, wanted);
    out[r].rotation = (swing * regions[r].motion.rotation).normalized();
    out[r].translation = points[ua] - out[r].rotation * s.rest[ua];
  }
  return out;
}

}  // namespace msk::fusion
