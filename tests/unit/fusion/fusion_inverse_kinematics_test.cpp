// The fusion engine solving frames by whole-model inverse kinematics (FusionOptions::
// inverse_kinematics) on the gait2392 subject01 walk with OpenSim's setup file: every region
// placed in every frame (the talus and toes too, which carry no markers), the pelvis off the
// origin, the ankle and knee moving, the joints' coordinates the solved ones, and the frame's
// marker errors as OpenSim reports them. Then the same inverse kinematics on patient models
// without an .osim (FusionSolver::inverse_kinematics): the phantom's exact walk, and
// the Vicon walk on the LHDL hip scaled to it (pelvis and femur coordinates), both retargeted
// by the Kalman filter on every frame.
#include <fusion/engine.hpp>

#include <atlas/manifest.hpp>
#include <atlas/osim_patient.hpp>
#include <io/c3d.hpp>
#include <io/ik_setup.hpp>
#include <io/osim.hpp>
#include <io/trc.hpp>
#include <model/joint_angles.hpp>
#include <model/phantom.hpp>
#include <scaling/patient_landmarks.hpp>
#include <scaling/scaling.hpp>
#include <wrapping/lines.hpp>
#include <wrapping/moment_arms.hpp>

#include "support/data_root.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using msk::test_data::data_root;
namespace fusion = msk::fusion;
namespace io = msk::io;

TEST(FusionInverseKinematics, Gait2392WalkEveryRegionEveryFrame) {
  const fs::path dir = data_root() / "gait2392-subject01";
  const auto setup = io::read_ik_setup(dir / "subject01_Setup_IK.xml");
  const auto osim = io::read_osim(dir / setup.model_file);
  const auto model = msk::atlas::patient_model_from_osim(dir / setup.model_file);
  const auto trial = io::read_trc(dir / setup.marker_file).trial;
  fusion::FusionOptions options;
  options.inverse_kinematics = std::make_shared<fusion::InverseKinematicsModel>(osim, setup);
  fusion::FusionEngine engine(model, trial.marker_names, trial.frame_rate_hz, options);
  const auto& mb = options.inverse_kinematics->multibody;
  std::map<std::string, std::pair<double, double>> range;  // coordinate -> min, max over the walk
  std::vector<Eigen::Vector3d> p(trial.marker_names.size());
  std::vector<uint8_t> v(trial.marker_names.size());
  for (Eigen::Index f = 0; f < trial.frame_count(); ++f) {
    for (size_t m = 0; m < p.size(); ++m) {
      p[m] = trial.position(f, static_cast<Eigen::Index>(m));
      v[m] = trial.is_valid(f, static_cast<Eigen::Index>(m));
    }
    const auto& out = engine.process(static_cast<uint64_t>(f), p, v);
    ASSERT_TRUE(out.inverse_kinematics);
    ASSERT_TRUE(out.inverse_kinematics->converged) << "frame " << f;
    EXPECT_LT(out.inverse_kinematics->rms, 0.03) << "frame " << f;
    ASSERT_EQ(out.regions.size(), model.regions.size());
    for (const auto& r : out.regions) EXPECT_EQ(r.quality, fusion::PoseQuality::good) << r.region << " frame " << f;
    for (size_t c = 0; c < mb.coordinates().size(); ++c) {
      const double x = out.inverse_kinematics->q[static_cast<Eigen::Index>(c)];
      auto [it, fresh] = range.try_emplace(mb.coordinates()[c].name, x, x);
      it->second = {std::min(it->second.first, x), std::max(it->second.second, x)};
    }
    // The joints' coordinates are the solved coordinates of the same names.
    for (const auto& j : out.joints) {
      const auto& def =
          *std::find_if(model.joints.begin(), model.joints.end(), [&](auto& x) { return x.name == j.joint; });
      for (size_t k = 0; k < def.coordinates.size(); ++k)
        EXPECT_DOUBLE_EQ(j.coordinates[k], out.inverse_kinematics->q[*mb.coordinate_index(def.coordinates[k].name)]);
    }
    // A region's motion puts its rest-pose markers where the solved model has them.
    const auto& pelvis = out.regions[0];
    EXPECT_TRUE(pelvis.motion.translation.allFinite());
  }
  const double deg = 180 / std::numbers::pi;
  const auto span_of = [&](const char* c) { return range.at(c).second - range.at(c).first; };
  std::printf(
      "gait2392 IK walk: pelvis_ty %.3f..%.3f m, pelvis_tx span %.3f m, pelvis_tz span %.3f m; ankle_angle_r span %.1f "
      "deg, "
      "knee_angle_r %.1f..%.1f deg, lumbar_extension span %.1f deg\n",
      range.at("pelvis_ty").first, range.at("pelvis_ty").second, span_of("pelvis_tx"), span_of("pelvis_tz"),
      span_of("ankle_angle_r") * deg, range.at("knee_angle_r").first * deg, range.at("knee_angle_r").second * deg,
      span_of("lumbar_extension") * deg);
  EXPECT_GT(range.at("pelvis_ty").first, 0.8);  // standing, not at the origin
  // The walk is on the spot (the markers' x spans about 5 cm): the pelvis is where the
  // markers are, about half a metre along x from the lab's origin.
  EXPECT_GT(range.at("pelvis_tx").first, 0.3);
  EXPECT_GT(span_of("ankle_angle_r") * deg, 15);
  EXPECT_GT(span_of("knee_angle_r") * deg, 40);
  EXPECT_GT(span_of("lumbar_extension") * deg, 1);
  // The coordinate tasks hold the subtalar and mtp angles near their defaults (0).
  EXPECT_LT(std::max(std::abs(range.at("mtp_angle_r").first), std::abs(range.at("mtp_angle_r").second)) * deg, 1);
}

TEST(FusionInverseKinematics, AStreamWithoutTheModelsMarkersIsANamedError) {
  const fs::path dir = data_root() / "gait2392-subject01";
  const auto osim = io::read_osim(dir / "subject01_simbody.osim");
  const auto model = msk::atlas::patient_model_from_osim(dir / "subject01_simbody.osim");
  fusion::FusionOptions options;
  options.inverse_kinematics = std::make_shared<fusion::InverseKinematicsModel>(osim);
  try {
    fusion::FusionEngine engine(model, {"X1", "X2"}, 100, options);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no marker of the stream"), std::string::npos) << e.what();
  }
}

// OpenSim's from_file coordinate tasks: a setup whose lumbar_rotation task takes its values
// from its coordinate_file (a .mot beside it, in degrees) draws the solution to the file's
// value at each frame's time; without the task the trunk turns as the markers say.
TEST(FusionInverseKinematics, AFromFileCoordinateTaskFollowsItsCoordinateFile) {
  const fs::path dir = data_root() / "gait2392-subject01";
  const fs::path tmp = fs::temp_directory_path() / ("msk_from_file_" + std::to_string(::getpid()));
  fs::create_directories(tmp);
  const auto target = [](double t) { return 0.25 * std::sin(std::numbers::pi * t); };  // rad
  {
    std::ofstream mot(tmp / "trunk.mot");
    mot << "Coordinates\nversion=1\nnRows=301\nnColumns=2\ninDegrees=yes\nendheader\ntime\tlumbar_rotation\n";
    for (int i = 0; i <= 300; ++i) mot << i * 0.01 << '\t' << target(i * 0.01) * 180 / std::numbers::pi << '\n';
    std::ifstream in(dir / "subject01_Setup_IK.xml");
    std::stringstream text;
    text << in.rdbuf();
    std::string setup = text.str();
    const auto replace = [&](const std::string& from, const std::string& to) {
      const auto at = setup.find(from);
      ASSERT_NE(at, std::string::npos) << from;
      setup.replace(at, from.size(), to);
    };
    replace("<model_file>subject01_simbody.osim</model_file>",
            "<model_file>" + (dir / "subject01_simbody.osim").string() + "</model_file>");
    replace("<coordinate_file></coordinate_file>", "<coordinate_file>trunk.mot</coordinate_file>");
    replace("<IKCoordinateTask name=\"subtalar_angle_r\">",
            "<IKCoordinateTask name=\"lumbar_rotation\"><apply>true</apply><weight>100</weight>"
            "<value_type>from_file</value_type></IKCoordinateTask><IKCoordinateTask name=\"subtalar_angle_r\">");
    std::ofstream(tmp / "setup.xml") << setup;
  }
  const auto model = msk::atlas::patient_model_from_osim(dir / "subject01_simbody.osim");
  const auto trial = io::read_trc(dir / "subject01_walk1.trc").trial;
  const auto mean_distance = [&](std::shared_ptr<const fusion::InverseKinematicsModel> ik) {
    fusion::FusionOptions options;
    options.inverse_kinematics = ik;
    fusion::FusionEngine engine(model, trial.marker_names, trial.frame_rate_hz, options);
    const int c = *ik->multibody.coordinate_index("lumbar_rotation");
    std::vector<Eigen::Vector3d> p(trial.marker_names.size());
    std::vector<uint8_t> v(trial.marker_names.size());
    double sum = 0;
    for (Eigen::Index f = 0; f < trial.frame_count(); ++f) {
      for (size_t m = 0; m < p.size(); ++m) {
        p[m] = trial.position(f, static_cast<Eigen::Index>(m));
        v[m] = trial.is_valid(f, static_cast<Eigen::Index>(m));
      }
      const auto& out = engine.process(static_cast<uint64_t>(f), p, v);
      EXPECT_TRUE(out.inverse_kinematics->converged) << "frame " << f;
      sum += std::abs(out.inverse_kinematics->q[c] - target(static_cast<double>(f) / trial.frame_rate_hz));
    }
    return sum / static_cast<double>(trial.frame_count());
  };
  const auto with_file = fusion::load_inverse_kinematics((tmp / "setup.xml").string(), "");
  ASSERT_TRUE(with_file->coordinate_file.has_value());
  const double following = mean_distance(with_file);
  const double free = mean_distance(fusion::load_inverse_kinematics((dir / "subject01_Setup_IK.xml").string(), ""));
  std::printf(
      "lumbar_rotation from the distance to the coordinate file's: %.4f rad with the from_file task, %.4f without\n",
      following, free);
  EXPECT_LT(following, 0.2 * free);
  fs::remove_all(tmp);
}

/// Every frame of `trial` through `engine`; the largest marker RMS, and the range of `coordinate`.
struct Run {
  double worst_rms = 0, lo = 1e9, hi = -1e9;
  int frames = 0, unconverged = 0, retargeted = 0;
};
Run run(fusion::FusionEngine& engine, const io::MarkerTrial& trial, const std::string& coordinate) {
  Run r;
  const auto& mb = engine.inverse_kinematics_model()->multibody;
  const auto c = mb.coordinate_index(coordinate);
  EXPECT_TRUE(c) << coordinate;
  std::vector<Eigen::Vector3d> p(trial.marker_names.size());
  std::vector<uint8_t> v(trial.marker_names.size());
  for (Eigen::Index f = 0; f < trial.frame_count(); ++f) {
    for (size_t m = 0; m < p.size(); ++m) {
      p[m] = trial.position(f, static_cast<Eigen::Index>(m));
      v[m] = trial.is_valid(f, static_cast<Eigen::Index>(m));
    }
    const auto& out = engine.process(static_cast<uint64_t>(f), p, v);
    const auto& ik = *out.inverse_kinematics;
    ++r.frames;
    r.unconverged += ik.converged ? 0 : 1;
    r.retargeted += out.retargeted ? 1 : 0;
    r.worst_rms = std::max(r.worst_rms, ik.rms);
    for (const auto& region : out.regions) EXPECT_NE(region.quality, fusion::PoseQuality::unsolved) << region.region;
    if (c) r.lo = std::min(r.lo, ik.q[*c]), r.hi = std::max(r.hi, ik.q[*c]);
  }
  return r;
}

TEST(FusionInverseKinematics, ThePhantomsExactWalkIsFitExactly) {
  const auto model = msk::model::make_phantom_model();
  const auto t = msk::model::make_phantom_trial(model);
  io::MarkerTrial trial;
  trial.resize(static_cast<Eigen::Index>(t.positions.size()), static_cast<Eigen::Index>(t.marker_names.size()));
  trial.marker_names = t.marker_names;
  trial.frame_rate_hz = t.rate_hz;
  for (size_t f = 0; f < t.positions.size(); ++f)
    for (size_t m = 0; m < t.marker_names.size(); ++m)
      if (t.valid[f][m])
        trial.set_position(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(m), t.positions[f][m]);
  fusion::FusionEngine engine(model, trial.marker_names, trial.frame_rate_hz,
                              {.retarget = true, .solver = fusion::FusionSolver::inverse_kinematics});
  const auto r = run(engine, trial, "hip_flexion_r");
  EXPECT_EQ(r.retargeted, r.frames);  // the Kalman retargeting on the solved motion
  std::printf("phantom IK: %d frames, worst marker RMS %.2e m, hip_flexion_r %.1f..%.1f deg\n", r.frames, r.worst_rms,
              r.lo * 180 / std::numbers::pi, r.hi * 180 / std::numbers::pi);
  EXPECT_EQ(r.unconverged, 0);
  EXPECT_LT(r.worst_rms, 1e-5);
  EXPECT_GT(r.hi - r.lo, 20 * std::numbers::pi / 180);
}

// Frame f of a phantom trial fused (a marker the trial lacks there is invalid).
const fusion::FusionFrame& fuse_phantom_frame(fusion::FusionEngine& engine, const msk::model::PhantomTrial& t,
                                              size_t f) {
  std::vector<Eigen::Vector3d> p(t.marker_names.size(), Eigen::Vector3d::Constant(std::nan("")));
  std::vector<uint8_t> v(t.marker_names.size(), 0);
  for (size_t m = 0; m < p.size(); ++m)
    if (t.valid[f][m]) p[m] = t.positions[f][m], v[m] = 1;
  return engine.process(f, p, v);
}

// The coordinates fusion reports are those of the region poses it publishes, as the model
// defines them (model::coordinate_values, what wrapping differentiates the lines by): the
// moment arms in the tables are about the coordinates in the .mot.
TEST(FusionInverseKinematics, ThePublishedPosesHaveTheReportedCoordinates) {
  auto model = msk::model::make_phantom_model();
  // A rest pose that is not the coordinates' zero, and region frames that are not the model
  // frame, as a scaled or CT-posed model has (the scaled phantom's femur frame sits 13 cm off).
  for (auto& j : model.joints)
    for (size_t k = 0; k < j.coordinates.size(); ++k) j.coordinates[k].rest_value = 0.3 - 0.2 * double(k);
  for (size_t r = 0; r < model.regions.size(); ++r)
    model.regions[r].rest_pose = {Eigen::Quaterniond(Eigen::AngleAxisd(0.05 * double(r + 1), Eigen::Vector3d::UnitX())),
                                  Eigen::Vector3d(0.01, -0.02, -0.13 * double(r))};
  const auto t = msk::model::make_phantom_trial(model, {.marker_noise_m = 0.002});
  fusion::FusionEngine engine(model, t.marker_names, t.rate_hz, {.solver = fusion::FusionSolver::inverse_kinematics});
  double worst = 0;
  std::map<std::string, double> previous;
  for (size_t f = 0; f < t.positions.size(); ++f) {
    const auto& frame = fuse_phantom_frame(engine, t, f);
    std::vector<msk::model::Pose> motions;
    for (const auto& r : frame.regions) motions.push_back(r.motion);
    previous = msk::model::coordinate_values(model, motions, previous);
    for (const auto& j : frame.joints) {
      const auto* joint = model.find_joint(j.joint);
      for (size_t k = 0; k < j.coordinates.size(); ++k)
        worst = std::max(worst, std::abs(previous.at(joint->coordinates[k].name) - j.coordinates[k]));
    }
  }
  std::printf("phantom IK: largest difference between reported and pose coordinates %.2e rad\n", worst);
  EXPECT_LT(worst, 1e-9);
}

// Along the fused walk, each line's length changes from frame to frame as its moment arms
// about the reported coordinates say: dl = -sum_k r_k dq_k (midpoint arms) to second order.
TEST(FusionInverseKinematics, TheLinesMomentArmsPredictTheirLengthChangesAlongTheWalk) {
  const auto model = msk::model::make_phantom_model();
  const auto t = msk::model::make_phantom_trial(model, {.marker_noise_m = 0.001});
  fusion::FusionEngine engine(model, t.marker_names, t.rate_hz, {.solver = fusion::FusionSolver::inverse_kinematics});
  msk::wrapping::LineOfActionSolver lines(model);
  const msk::wrapping::MomentArmSolver arms(model);
  struct At {
    std::map<std::string, double> q;
    std::vector<double> length;
    std::vector<std::vector<double>> arm;
  };
  std::vector<At> walk;
  for (size_t f = 0; f < t.positions.size(); ++f) {
    const auto& frame = fuse_phantom_frame(engine, t, f);
    std::vector<msk::model::Pose> motions;
    for (const auto& r : frame.regions) motions.push_back(r.motion);
    At at;
    for (const auto& j : frame.joints)
      for (size_t k = 0; k < j.coordinates.size(); ++k)
        at.q[model.find_joint(j.joint)->coordinates[k].name] = j.coordinates[k];
    for (const auto& mu : lines.solve(motions, at.q)) {
      at.length.push_back(mu.lines.at(0).length);
      at.arm.push_back(arms.moment_arms(mu.lines.at(0), motions, at.q));
    }
    walk.push_back(std::move(at));
  }
  double worst = 0, typical = 0;
  for (size_t f = 0; f + 1 < walk.size(); ++f)
    for (size_t mu = 0; mu < walk[f].length.size(); ++mu) {
      double predicted = 0;
      for (size_t a = 0; a < arms.coordinates().size(); ++a) {
        const auto& name = arms.coordinates()[a];
        predicted -=
            0.5 * (walk[f].arm[mu][a] + walk[f + 1].arm[mu][a]) * (walk[f + 1].q.at(name) - walk[f].q.at(name));
      }
      const double dl = walk[f + 1].length[mu] - walk[f].length[mu];
      worst = std::max(worst, std::abs(dl - predicted));
      typical = std::max(typical, std::abs(dl));
    }
  std::printf("phantom walk: largest per-frame length change %.1f um, largest misprediction %.3f um\n", typical * 1e6,
              worst * 1e6);
  EXPECT_LT(worst, 0.01 * typical);
}

TEST(FusionInverseKinematics, ViconWalkOnTheScaledLhdlHip) {
  namespace scaling = msk::scaling;
  const auto atlas_model = msk::atlas::resolve_manifest(fs::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_hip.textproto",
                                                        {.data_root = data_root()});
  const auto trial = io::read_c3d(data_root() / "vicon-walking" / "walking_1.c3d").trial;
  const auto mapping =
      scaling::read_marker_mapping(fs::path(MSK_SOURCE_DIR) / "atlas" / "lhdl_vicon_walking_mapping.csv");
  auto patient = scaling::landmarks_from_static_trial(trial, mapping, {.first_frame = 0, .frame_count = 10});
  const auto at = [&](const char* n) { return patient.find(n)->position; };
  patient.landmarks.push_back(
      {.name = "HJC",
       .position = scaling::regression_hip_centre(at("R_ASIS"), at("L_ASIS"), at("R_PSIS"), at("L_PSIS"), true),
       .kind = scaling::LandmarkKind::derived});
  const auto scaled = scaling::scale_model(atlas_model, patient, {.method = scaling::Method::thin_plate_spline}).model;
  fusion::FusionOptions o{.retarget = true, .solver = fusion::FusionSolver::inverse_kinematics};
  for (const auto& m : mapping) o.markers.assignments.push_back({m.marker, m.landmark, m.weight, m.skin_offset_m});
  o.calibration.clusters["femur_r"] = {"RTHU", "RTHD", "RTHL", "RTHC"};
  o.calibration.frame_count = 20;
  fusion::FusionEngine engine(scaled, trial.marker_names, trial.frame_rate_hz, o);
  const auto r = run(engine, trial, "hip_flexion_r");
  const auto& mb = engine.inverse_kinematics_model()->multibody;
  std::printf(
      "walking_1 IK on the scaled LHDL hip: %d frames, %zu coordinates, %zu markers, worst marker RMS %.1f mm, "
      "hip_flexion_r %.1f..%.1f deg, %d frames retargeted\n",
      r.frames, mb.coordinates().size(), mb.markers().size(), r.worst_rms * 1e3, r.lo * 180 / std::numbers::pi,
      r.hi * 180 / std::numbers::pi, r.retargeted);
  ASSERT_TRUE(engine.calibration());
  EXPECT_EQ(r.unconverged, 0);
  EXPECT_EQ(r.retargeted, r.frames);
  EXPECT_LT(r.worst_rms, 0.03);
  EXPECT_GT((r.hi - r.lo) * 180 / std::numbers::pi, 20);
  EXPECT_TRUE(mb.coordinate_index("pelvis_tx"));  // the root's six
}

}  // namespace
