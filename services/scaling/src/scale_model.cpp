// scale_model: targets, guide fields, one of the three methods, then every part carried along.
#include "apply.hpp"
#include "deformation.hpp"
#include "report.hpp"
#include "surface_set.hpp"

#include <model/errors.hpp>

#include <chrono>
#include <stdexcept>

namespace msk::scaling {

Method parse_method(const std::string& name) {
  if (name == "marker-pair") return Method::marker_pair;
  if (name == "laplacian") return Method::laplacian;
  if (name == "tps") return Method::thin_plate_spline;
  throw std::invalid_argument("unknown scaling method '" + name + "' (marker-pair, laplacian, tps)");
}

std::string to_string(Method method) {
  switch (method) {
    case Method::marker_pair:
      return "marker-pair";
    case Method::laplacian:
      return "laplacian";
    case Method::thin_plate_spline:
      return "tps";
  }
  return "?";
}

namespace {

using Eigen::Vector3d;

void check_atlas(const model::PatientModel& atlas) {
  for (const auto& part : atlas.meshes) {
    try {
      part.mesh.check();
    } catch (const std::invalid_argument& e) {
      throw model::ModelError("atlas mesh '" + part.name + "': " + e.what());
    }
    if (part.mesh.triangle_count() == 0) throw model::ModelError("atlas mesh '" + part.name + "' has no triangles");
  }
}

// A skin marker's bony point lies skin_offset inside it, along the bone's outward direction.
void skin_to_bone(detail::Targets& targets, const detail::SurfaceSet& set) {
  for (auto& t : targets.points) {
    const auto bones = set.bones_of(t.region);
    if (bones.empty()) continue;
    const detail::Anchor a = set.anchor_exhaustive(bones, t.atlas);
    const double off_surface = a.offset.norm();
    if (off_surface > 0.03 && t.kind != LandmarkKind::derived)
      targets.warnings.push_back("landmark '" + t.name + "' is " + std::to_string(off_surface * 1e3) +
                                 " mm from every bone of region '" + t.region + "'");
    if (t.kind != LandmarkKind::skin || t.skin_offset_m == 0) continue;
    Vector3d n;
    if (off_surface > 1e-3) {
      n = a.offset / off_surface;
    } else {
      const Vector3d p0 = set.rest().row(a.vertex[0]), p1 = set.rest().row(a.vertex[1]),
                     p2 = set.rest().row(a.vertex[2]);
      n = (p1 - p0).cross(p2 - p0).normalized();
    }
    t.target -= t.skin_offset_m * n;
    t.kind = LandmarkKind::bony;
  }
}

// A landmark its region's affine cannot explain is probably mislabelled or misplaced.
void warn_far_landmarks(detail::Targets& targets, const std::map<std::string, detail::Affine>& fields, double far_m) {
  for (const auto& t : targets.points) {
    const auto it = fields.find(t.region);
    if (it == fields.end()) continue;
    const double miss = (it->second(t.atlas) - t.target).norm();
    if (miss > far_m)
      targets.warnings.push_back("landmark '" + t.name + "' is " + std::to_string(miss * 1e3) +
                                 " mm from where region '" + t.region +
                                 "' as a whole puts it (mislabelled or misplaced?)");
  }
}

}  // namespace

ScalingResult scale_model(const model::PatientModel& atlas, const PatientLandmarks& patient,
                          const ScalingOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check_atlas(atlas);
  detail::Targets targets = detail::align_targets(atlas, patient);
  const detail::SurfaceSet set(atlas);
  skin_to_bone(targets, set);
  const auto fields = detail::region_fields(atlas, targets, options.affine_regularisation);
  warn_far_landmarks(targets, fields, options.far_landmark_m);
  detail::Deformation d;
  switch (options.method) {
    case Method::marker_pair:
      d = detail::marker_pair_deformation(set, targets);
      break;
    case Method::laplacian:
      d = detail::laplacian_deformation(set, targets, fields, options);
      break;
    case Method::thin_plate_spline:
      d = detail::tps_deformation(atlas, targets, options.tps);
      break;
  }
  ScalingResult result{.model = detail::apply_deformation(atlas, d)};
  result.model.source = atlas.source + " scaled (" + to_string(options.method) + ") to " + patient.source;
  const double scaling_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.report = detail::measure(atlas, result.model, targets, d, set, options.laplacian.attachment_max_distance_m);
  result.report.decimation_seconds = d.decimation_seconds;
  result.report.method = options.method;
  result.report.seconds = scaling_seconds;
  result.report.report_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() - scaling_seconds;
  return result;
}

}  // namespace msk::scaling
