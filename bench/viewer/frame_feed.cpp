// The viewer benchmark's synthetic frames on the pipeline's topics.
#include "frame_feed.hpp"

#include <bus/sample_info.hpp>
#include <viewer_node/viewer_bridge.hpp>

#include <cmath>

namespace bench {

namespace topics = msk::viewer::topics;

namespace {

bus::QosSettings stream() { return bus::qos_for(bus::QosProfile::stream, 8); }

/// The mean of an attachment area (model frame), or `fallback` when it is empty.
Eigen::Vector3d centre_of(const std::vector<msk::model::Landmark>& area, const Eigen::Vector3d& fallback) {
  if (area.empty()) return fallback;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& l : area) c += l.position;
  return c / static_cast<double>(area.size());
}

}  // namespace

FrameFeed::FrameFeed(const bus::Participant& participant, const msk::model::PatientModel& model, FeedOptions options)
    : model_(model),
      options_(options),
      regions_(participant, topics::regions, stream()),
      joints_(participant, topics::joints, stream()),
      markers_(participant, topics::markers, stream()),
      lines_(participant, topics::lines, stream()),
      meshes_(participant, topics::meshes, stream()),
      fibres_(participant, topics::fibres, stream()) {}

bool FrameFeed::wait_for_readers(size_t n, std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (regions_.matched() >= n && meshes_.matched() >= n && fibres_.matched() >= n && joints_.matched() >= 1 &&
        markers_.matched() >= 1 && lines_.matched() >= 1)
      return true;
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

msk::wire::FrameHeader FrameFeed::header(uint64_t frame) const {
  return {.frame_index = frame, .source_stamp_ns = bus::now_ns(), .model_revision = model_.revision};
}

void FrameFeed::publish(uint64_t frame) {
  const double phase = 0.05 * static_cast<double>(frame);
  msk::wire::RegionPoses poses{.subject = model_.subject, .header = header(frame)};
  for (const auto& r : model_.regions) {
    const double a = r.parent.empty() ? 0.0 : 0.3 * std::sin(phase);
    poses.poses.push_back(
        {.region = r.name, .transform = {.q = {std::cos(a / 2), 0, 0, std::sin(a / 2)}, .t = {0, 0, 0}}});
  }
  regions_.write(poses);
  joints_.write({.subject = model_.subject,
                 .header = header(frame),
                 .joints = {{.joint = "hip_r", .coordinates = {0.3 * std::sin(phase), 0.05, 0.02}}}});
  msk::wire::MarkerFrame markers{.subject = model_.subject, .header = header(frame)};
  for (const auto& r : model_.regions) {
    const double a = r.parent.empty() ? 0.0 : 0.3 * std::sin(phase);
    const Eigen::AngleAxisd turn(a, Eigen::Vector3d::UnitZ());
    for (const auto& l : r.landmarks) {
      const Eigen::Vector3d p = turn * l.position;
      markers.positions.insert(markers.positions.end(), {float(p.x()), float(p.y()), float(p.z())});
      markers.valid.push_back(true);
    }
  }
  markers_.write(markers);
  for (const auto& muscle : model_.muscles) {
    const auto* part = model_.find_mesh(muscle.mesh_part);
    if (!part) continue;
    const auto& v = part->mesh.vertices;
    const Eigen::Vector3d mid = v.colwise().mean().transpose();
    const Eigen::Vector3d a = centre_of(muscle.origin_area, mid), b = centre_of(muscle.insertion_area, mid);
    lines_.write({.subject = model_.subject,
                  .muscle = muscle.name,
                  .header = header(frame),
                  .lines = {{.name = muscle.name + "_line",
                             .points = {{a.x(), a.y(), a.z()}, {b.x(), b.y(), b.z()}},
                             .length = (b - a).norm()}}});
    msk::wire::DeformedMesh mesh{.subject = model_.subject, .muscle = muscle.name, .header = header(frame)};
    mesh.vertices.reserve(3 * static_cast<size_t>(v.rows()));
    for (Eigen::Index i = 0; i < v.rows(); ++i) {
      const Eigen::Vector3d p = v.row(i).transpose();
      const double bulge = 1.0 + 0.04 * std::sin(phase + 20.0 * p.z());
      const Eigen::Vector3d q = mid + bulge * (p - mid);
      for (int k = 0; k < 3; ++k) mesh.vertices.push_back(static_cast<float>(q[k]));
    }
    mesh.diagnostics.volume_error_percent = 0.5 * std::sin(phase);
    meshes_.write(mesh);
    const uint32_t n = options_.fibres_per_muscle ? options_.fibres_per_muscle : muscle.fibre_count;
    const uint32_t m = options_.fibre_segments ? options_.fibre_segments : muscle.fibre_segments;
    msk::wire::FibreSet fibres{.subject = model_.subject,
                               .muscle = muscle.name,
                               .header = header(frame),
                               .fibre_count = n,
                               .segment_count = m};
    const Eigen::Vector3d spread = (v.colwise().maxCoeff() - v.colwise().minCoeff()).transpose() * 0.2;
    for (uint32_t f = 0; f < n; ++f) {
      const Eigen::Vector3d offset =
          spread.cwiseProduct(Eigen::Vector3d(std::cos(f * 2.4), std::sin(f * 2.4), 0)) * (0.3 + 0.7 * (f % 10) / 10.0);
      double length = 0;
      Eigen::Vector3d last = a + offset;
      for (uint32_t s = 0; s <= m; ++s) {
        const double t = double(s) / m;
        const Eigen::Vector3d p = a + t * (b - a) + offset * std::sin(t * 3.14159) * (1.0 + 0.2 * std::sin(phase));
        length += (p - last).norm();
        last = p;
        for (int k = 0; k < 3; ++k) fibres.points.push_back(static_cast<float>(p[k]));
      }
      fibres.lengths.push_back(static_cast<float>(length));
      fibres.rest_lengths.push_back(static_cast<float>((b - a).norm() * 1.05));
    }
    fibres_.write(fibres);
  }
}

}  // namespace bench
