/// \file The fusion benchmark's inputs (cases.hpp): real data from the shared data root and
/// the phantom.
#include "cases.hpp"

#include <atlas/manifest.hpp>
#include <atlas/osim_patient.hpp>
#include <io/c3d.hpp>
#include <io/trc.hpp>
#include <model/phantom.hpp>
#include <scaling/patient_landmarks.hpp>
#include <scaling/scaling.hpp>

#include <algorithm>
#include <stdexcept>

namespace bench {

namespace fs = std::filesystem;

FrameData frame_data(const msk::io::MarkerTrial& trial) {
  FrameData out;
  const auto n = static_cast<size_t>(trial.marker_count());
  for (Eigen::Index f = 0; f < trial.frame_count(); ++f) {
    std::vector<Eigen::Vector3d> p(n, Eigen::Vector3d::Zero());
    std::vector<uint8_t> v(n, 0);
    for (size_t m = 0; m < n; ++m) {
      const auto mi = static_cast<Eigen::Index>(m);
      if (!trial.is_valid(f, mi)) continue;
      v[m] = 1;
      p[m] = trial.position(f, mi);
    }
    out.positions.push_back(std::move(p));
    out.valid.push_back(std::move(v));
  }
  return out;
}

FusionCase lhdl_case(const fs::path& data, const fs::path& repo) {
  FusionCase c{.name = "lhdl_hip",
               .input = "lhdl_hip.textproto scaled (TPS) to vicon-walking/walking_1.c3d, thigh cluster calibrated",
               .mapping = (repo / "atlas" / "lhdl_vicon_walking_mapping.csv").string(),
               .clusters = {{"femur_r", {"RTHU", "RTHD", "RTHL", "RTHC"}}},
               .target_us = 20};
  const auto atlas = msk::atlas::resolve_manifest(repo / "atlas" / "lhdl_hip.textproto", {.data_root = data});
  c.trial = msk::io::read_c3d(data / "vicon-walking" / "walking_1.c3d").trial;
  const auto mapping = msk::scaling::read_marker_mapping(c.mapping);
  for (const auto& m : mapping) c.markers.assignments.push_back({m.marker, m.landmark, m.weight});
  auto patient = msk::scaling::landmarks_from_static_trial(c.trial, mapping, {.first_frame = 0, .frame_count = 10});
  const auto at = [&](const char* n) { return patient.find(n)->position; };
  patient.landmarks.push_back(
      {.name = "HJC",
       .position = msk::scaling::regression_hip_centre(at("R_ASIS"), at("L_ASIS"), at("R_PSIS"), at("L_PSIS"), true),
       .kind = msk::scaling::LandmarkKind::derived});
  c.model = msk::scaling::scale_model(atlas, patient, {.method = msk::scaling::Method::thin_plate_spline}).model;
  return c;
}

FusionCase gait2392_case(const fs::path& data) {
  const fs::path dir = data / "gait2392-subject01";
  FusionCase c{.name = "gait2392", .input = "subject01_simbody.osim with subject01_walk1.trc", .target_us = 100};
  c.model = msk::atlas::patient_model_from_osim(dir / "subject01_simbody.osim");
  c.trial = msk::io::read_trc(dir / "subject01_walk1.trc").trial;
  c.ik_setup = (dir / "subject01_Setup_IK.xml").string();
  return c;
}

FusionCase phantom_case(int frames, bool swapped) {
  FusionCase c{.name = swapped ? "phantom_swapped" : "phantom",
               .input = swapped ? "phantom walk, RASI and RTHU swapped in every frame" : "phantom walk, exact markers"};
  c.model = msk::model::make_phantom_model();
  auto t = msk::model::make_phantom_trial(c.model, {.frames = frames});
  const auto at = [&](const char* name) {
    const auto it = std::find(t.marker_names.begin(), t.marker_names.end(), name);
    if (it == t.marker_names.end()) throw std::runtime_error(std::string("phantom trial lacks ") + name);
    return static_cast<size_t>(it - t.marker_names.begin());
  };
  if (swapped)
    for (auto& frame : t.positions) std::swap(frame[at("RASI")], frame[at("RTHU")]);
  auto& trial = c.trial;
  trial.resize(static_cast<Eigen::Index>(t.positions.size()), static_cast<Eigen::Index>(t.marker_names.size()));
  trial.marker_names = t.marker_names;
  trial.frame_rate_hz = t.rate_hz;
  trial.times_s = t.times_s;
  trial.source = "phantom";
  for (size_t f = 0; f < t.positions.size(); ++f)
    for (size_t m = 0; m < t.marker_names.size(); ++m) {
      const auto fi = static_cast<Eigen::Index>(f), mi = static_cast<Eigen::Index>(m);
      if (swapped || t.valid[f][m]) trial.set_position(fi, mi, t.positions[f][m]);
    }
  return c;
}

}  // namespace bench
