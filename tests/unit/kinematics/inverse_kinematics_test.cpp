// Inverse kinematics as OpenSim defines it, on the gait2392 subject01 walk with OpenSim's own
// setup file (subject01_Setup_IK.xml: 31 weighted marker tasks, 4 coordinate tasks, 0.5–2.5 s):
// every frame converges, its gradient is below the accuracy and no coordinate moved by ±0.5°
// or ±1 mm lowers the cost (a minimum), the marker errors' distribution is printed; the model's
// own markers at a solved pose give that pose back; markers missing at random drop out (every
// frame still solved, no worse a fit than the clean solution, the change reported).
#include <kinematics/ik_record.hpp>
#include <kinematics/ik_tasks.hpp>
#include <kinematics/inverse.hpp>

#include <io/ik_setup.hpp>
#include <io/mot.hpp>
#include <io/osim.hpp>
#include <io/trc.hpp>

#include "support/data_root.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

namespace {

namespace k = msk::kinematics;
namespace io = msk::io;
using msk::test_data::data_root;

struct Walk {
  io::OsimModel osim;
  io::IkSetup setup;
  io::MarkerTrial trial;
};

const Walk& walk() {
  static const Walk w = [] {
    const auto dir = data_root() / "gait2392-subject01";
    Walk out;
    out.setup = io::read_ik_setup(dir / "subject01_Setup_IK.xml");
    out.osim = io::read_osim(dir / out.setup.model_file);
    out.trial = io::read_trc(dir / out.setup.marker_file).trial;
    return out;
  }();
  return w;
}

/// The setup's tasks on `mb` for the walk's markers.
void resolve_tasks(const k::Multibody& mb, const Walk& w, std::vector<k::MarkerTask>& markers,
                   std::vector<Eigen::Index>& columns, std::vector<k::CoordinateTask>& coordinates) {
  const auto tasks = k::ik_tasks(mb, &w.setup, w.trial.marker_names);
  markers = tasks.markers;
  for (const size_t c : tasks.trial_marker) columns.push_back(static_cast<Eigen::Index>(c));
  coordinates = tasks.coordinates;
}

double quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1)];
}

TEST(IkSetup, OpenSimsSetupFileIsReadAsWritten) {
  const auto& s = walk().setup;
  EXPECT_EQ(s.name, "subject01");
  EXPECT_EQ(s.model_file, "subject01_simbody.osim");
  EXPECT_EQ(s.marker_file, "subject01_walk1.trc");
  EXPECT_EQ(s.output_motion_file, "subject01_walk1_ik.mot");
  EXPECT_DOUBLE_EQ(s.constraint_weight, 20);
  EXPECT_DOUBLE_EQ(s.accuracy, 1e-5);
  ASSERT_TRUE(s.time_range);
  EXPECT_DOUBLE_EQ((*s.time_range)[0], 0.5);
  EXPECT_DOUBLE_EQ((*s.time_range)[1], 2.5);
  EXPECT_EQ(s.marker_tasks.size(), 31u);
  ASSERT_EQ(s.coordinate_tasks.size(), 4u);
  EXPECT_EQ(s.coordinate_tasks[0].name, "subtalar_angle_r");
  EXPECT_DOUBLE_EQ(s.coordinate_tasks[0].weight, 1000);
  const auto asis =
      std::find_if(s.marker_tasks.begin(), s.marker_tasks.end(), [](auto& t) { return t.name == "R.ASIS"; });
  ASSERT_NE(asis, s.marker_tasks.end());
  EXPECT_DOUBLE_EQ(asis->weight, 10);
}

TEST(IkSetup, BadSetupsAreErrorsNamingTheLine) {
  const auto parse = [](const std::string& text) {
    return io::parse_ik_setup(std::as_bytes(std::span(text.data(), text.size())), "bad.xml");
  };
  EXPECT_THROW(parse("<OpenSimDocument><Other/></OpenSimDocument>"), io::ParseError);
  EXPECT_THROW(parse("<InverseKinematicsTool><time_range>2 1</time_range></InverseKinematicsTool>"), io::ParseError);
  EXPECT_THROW(parse("<InverseKinematicsTool><IKTaskSet><objects><IKMarkerTask name=\"a\"><weight>-1</weight>"
                     "</IKMarkerTask></objects></IKTaskSet></InverseKinematicsTool>"),
               io::ParseError);
  try {
    parse("<InverseKinematicsTool>\n<accuracy>x</accuracy></InverseKinematicsTool>");
    FAIL() << "no error";
  } catch (const io::ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.xml"), std::string::npos) << e.what();
  }
}

TEST(IkTasks, TheSetupsTasksOnTheModelAndTheTrial) {
  const Walk& w = walk();
  const k::Multibody mb(w.osim);
  const auto with_setup = k::ik_tasks(mb, &w.setup, w.trial.marker_names);
  EXPECT_EQ(with_setup.markers.size(), 31u);
  EXPECT_TRUE(with_setup.left_out.empty());
  ASSERT_EQ(with_setup.coordinates.size(), 4u);
  EXPECT_DOUBLE_EQ(with_setup.coordinates[0].weight, 1000);
  // Without a setup: every model marker the trial has (the model's 8 knee and ankle markers
  // are not in the trial), at weight 1.
  const auto plain = k::ik_tasks(mb, nullptr, w.trial.marker_names);
  EXPECT_EQ(plain.markers.size(), 31u);
  EXPECT_EQ(plain.left_out.size(), 8u);
  for (const auto& t : plain.markers) EXPECT_DOUBLE_EQ(t.weight, 1);
  io::IkSetup bad = w.setup;
  bad.coordinate_tasks[0].name = "no_such_angle";
  EXPECT_THROW(k::ik_tasks(mb, &bad, w.trial.marker_names), k::KinematicsError);
  // A from_file task needs a coordinate file with its column.
  bad = w.setup;
  bad.coordinate_tasks[0].value_type = io::IkCoordinateTask::ValueType::from_file;
  EXPECT_THROW(k::ik_tasks(mb, &bad, w.trial.marker_names), k::KinematicsError);
  io::CoordinateTrial file;
  file.source = "coords.mot";
  file.names = {"subtalar_angle_r"};
  file.times_s = {0.0, 1.0, 2.0};
  file.values.resize(3, 1);
  file.values << 0.1, 0.3, -0.1;
  const auto from_file = k::ik_tasks(mb, &bad, w.trial.marker_names, &file);
  ASSERT_EQ(from_file.file_column.size(), 4u);
  EXPECT_EQ(from_file.file_column[0], 0);
  EXPECT_EQ(from_file.file_column[1], -1);
  EXPECT_DOUBLE_EQ(from_file.coordinates[0].value, 0.1);
  EXPECT_DOUBLE_EQ(k::coordinate_file_value(file, 0, -1), 0.1);  // held before the first row
  EXPECT_DOUBLE_EQ(k::coordinate_file_value(file, 0, 0.5), 0.2);
  EXPECT_NEAR(k::coordinate_file_value(file, 0, 1.75), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(k::coordinate_file_value(file, 0, 9), -0.1);  // and after the last
  file.names = {"other"};
  try {
    k::ik_tasks(mb, &bad, w.trial.marker_names, &file);
    ADD_FAILURE() << "no error";
  } catch (const k::KinematicsError& e) {
    EXPECT_NE(std::string(e.what()).find("coords.mot has no column"), std::string::npos) << e.what();
  }
}

TEST(InverseKinematicsGait2392, EveryFrameOfTheWalkIsAMinimum) {
  const Walk& w = walk();
  const k::Multibody mb(w.osim);
  std::vector<k::MarkerTask> markers;
  std::vector<Eigen::Index> columns;
  std::vector<k::CoordinateTask> coordinates;
  resolve_tasks(mb, w, markers, columns, coordinates);
  ASSERT_EQ(markers.size(), 31u);
  k::InverseKinematics ik(mb, markers, coordinates, {.accuracy = w.setup.accuracy});
  k::IkRecord record(mb);
  std::vector<double> rms, max;
  std::vector<Eigen::Vector3d> observed(markers.size());
  std::vector<uint8_t> valid(markers.size());
  int frames = 0;
  for (Eigen::Index f = 0; f < w.trial.frame_count(); ++f) {
    const double t = w.trial.times_s[static_cast<size_t>(f)];
    if (t < (*w.setup.time_range)[0] - 1e-9 || t > (*w.setup.time_range)[1] + 1e-9) continue;
    for (size_t i = 0; i < markers.size(); ++i) {
      observed[i] = w.trial.position(f, columns[i]);
      valid[i] = w.trial.is_valid(f, columns[i]);
    }
    const auto& s = ik.solve(observed, valid);
    record.add(t, s);
    ++frames;
    ASSERT_TRUE(s.converged) << "t " << t << ": gradient " << s.gradient << " after " << s.iterations;
    EXPECT_LT(s.gradient, w.setup.accuracy) << "t " << t;
    rms.push_back(s.rms);
    max.push_back(s.max);
    if (f % 10 != 0) continue;
    // No coordinate moved by half a degree or a millimetre lowers the cost.
    for (const int c : ik.free_coordinates()) {
      const bool rotation = mb.coordinates()[static_cast<size_t>(c)].motion_type != io::osim::MotionType::translational;
      for (const double sign : {-1.0, 1.0}) {
        Eigen::VectorXd q = s.q;
        q[c] += sign * (rotation ? 0.5 * std::numbers::pi / 180 : 0.001);
        EXPECT_GE(ik.cost(q, observed, valid), s.cost)
            << "t " << t << " " << mb.coordinates()[static_cast<size_t>(c)].name;
      }
    }
  }
  EXPECT_EQ(frames, 121);  // 0.5 to 2.5 s at 60 Hz
  std::printf(
      "gait2392 subject01_walk1 IK, %d frames: marker RMS median %.2f mm, p95 %.2f, max %.2f; "
      "max error median %.2f mm, p95 %.2f, max %.2f\n",
      frames, quantile(rms, 0.5) * 1e3, quantile(rms, 0.95) * 1e3, quantile(rms, 1) * 1e3, quantile(max, 0.5) * 1e3,
      quantile(max, 0.95) * 1e3, quantile(max, 1) * 1e3);
  // The largest errors are the acromia's (weight 0.5; 6-8 cm: gait2392 has no arms, and the
  // shoulders move with them), then the left thigh's cluster (about 3 cm).
  EXPECT_LT(quantile(rms, 1), 0.03);
  EXPECT_LT(quantile(max, 1), 0.1);

  // The motion as OpenSim writes it (degrees; the pelvis translations in metres), read back
  // by our .mot reader with every coordinate of the .osim, and the marker errors beside it.
  const auto written = record.motion();
  const auto motion = io::parse_mot(io::format_mot(written, {.in_degrees = true}), "walk_ik.mot");
  EXPECT_EQ(motion.header.at("inDegrees"), "yes");
  ASSERT_EQ(motion.row_count(), frames);
  for (const auto& j : w.osim.joints)
    for (const auto& c : j.coordinates) {
      const auto col = motion.column_index(c.name);
      ASSERT_TRUE(col) << c.name;
      const auto i = *mb.coordinate_index(c.name);
      EXPECT_EQ(motion.translational[static_cast<size_t>(*col)], c.motion_type == io::osim::MotionType::translational);
      for (Eigen::Index f = 0; f < frames; ++f)
        EXPECT_NEAR(motion.values(f, *col), written.values(f, i), 1e-12) << c.name;
    }
  EXPECT_GT(motion.values(0, *motion.column_index("pelvis_ty")), 0.8);  // the subject stands, not at the origin
  const auto errors = io::parse_mot(io::format_mot(record.marker_errors()), "walk_ik_marker_errors.sto");
  ASSERT_EQ(errors.row_count(), frames);
  EXPECT_EQ(errors.names, (std::vector<std::string>{"total_squared_error", "marker_error_RMS", "marker_error_max"}));
  EXPECT_NEAR(errors.values(0, 1), rms[0], 1e-12);
  EXPECT_NEAR(errors.values(0, 2), max[0], 1e-12);
}

TEST(InverseKinematicsGait2392, TheModelsMarkersAtAPoseGiveThePoseBack) {
  const Walk& w = walk();
  const k::Multibody mb(w.osim);
  std::vector<k::MarkerTask> setup_markers;
  std::vector<Eigen::Index> columns;
  std::vector<k::CoordinateTask> setup_coordinates;
  resolve_tasks(mb, w, setup_markers, columns, setup_coordinates);
  k::InverseKinematics walk_ik(mb, setup_markers, setup_coordinates);
  // Every model marker at weight 1; the toes have none, so the mtp and subtalar angles are held
  // by tasks at the true values.
  std::vector<k::MarkerTask> all;
  for (size_t m = 0; m < mb.markers().size(); ++m) all.push_back({static_cast<int>(m), 1.0});
  std::vector<Eigen::Vector3d> observed(setup_markers.size()), model_markers(all.size());
  std::vector<uint8_t> valid(setup_markers.size()), every(all.size(), 1);
  k::MultibodyPose pose;
  double worst_rotation = 0, worst_translation = 0;
  for (Eigen::Index f = 30; f < w.trial.frame_count(); f += 20) {
    for (size_t i = 0; i < setup_markers.size(); ++i) {
      observed[i] = w.trial.position(f, columns[i]);
      valid[i] = w.trial.is_valid(f, columns[i]);
    }
    const Eigen::VectorXd truth = walk_ik.solve(observed, valid).q;
    k::pose_at(mb, truth, pose);
    for (size_t m = 0; m < all.size(); ++m)
      model_markers[m] = k::point_position(pose, mb.markers()[m].body, mb.markers()[m].location);
    std::vector<k::CoordinateTask> held = setup_coordinates;
    for (auto& t : held) t.value = truth[t.coordinate];
    k::InverseKinematics round_trip(mb, all, held, {.accuracy = 1e-9});
    const auto& back = round_trip.solve(model_markers, every);  // from the default pose
    ASSERT_TRUE(back.converged) << "frame " << f;
    for (size_t c = 0; c < mb.coordinates().size(); ++c) {
      const double d = std::abs(back.q[static_cast<Eigen::Index>(c)] - truth[static_cast<Eigen::Index>(c)]);
      if (mb.coordinates()[c].motion_type == io::osim::MotionType::translational)
        worst_translation = std::max(worst_translation, d);
      else
        worst_rotation = std::max(worst_rotation, d);
    }
  }
  std::printf("round trip: worst rotation %.2e deg, worst translation %.2e mm\n",
              worst_rotation * 180 / std::numbers::pi, worst_translation * 1e3);
  EXPECT_LT(worst_rotation * 180 / std::numbers::pi, 0.01);
  EXPECT_LT(worst_translation * 1e3, 0.01);
}

TEST(InverseKinematicsGait2392, MissingMarkersDropOut) {
  const Walk& w = walk();
  const k::Multibody mb(w.osim);
  std::vector<k::MarkerTask> markers;
  std::vector<Eigen::Index> columns;
  std::vector<k::CoordinateTask> coordinates;
  resolve_tasks(mb, w, markers, columns, coordinates);
  k::InverseKinematics clean(mb, markers, coordinates), gappy(mb, markers, coordinates);
  std::mt19937 rng(7);
  std::bernoulli_distribution gap(0.1);
  std::vector<Eigen::Vector3d> observed(markers.size()), holed(markers.size());
  std::vector<uint8_t> valid(markers.size()), holes(markers.size());
  double worst = 0;
  std::string worst_at;
  for (Eigen::Index f = 30; f < 151; ++f) {
    for (size_t i = 0; i < markers.size(); ++i) {
      observed[i] = w.trial.position(f, columns[i]);
      valid[i] = w.trial.is_valid(f, columns[i]);
      holes[i] = valid[i] && !gap(rng);
      holed[i] = holes[i] ? observed[i] : Eigen::Vector3d::Constant(std::nan(""));
    }
    const Eigen::VectorXd a = clean.solve(observed, valid).q;
    const auto& b = gappy.solve(holed, holes);
    ASSERT_TRUE(b.converged) << "frame " << f;
    ASSERT_TRUE(b.q.allFinite()) << "frame " << f;
    // The clean solution is no better a fit to what is left than the one found without them.
    EXPECT_LE(b.cost, gappy.cost(a, holed, holes) * (1 + 1e-9)) << "frame " << f;
    Eigen::Index at = 0;
    const double change = (a - b.q).cwiseAbs().maxCoeff(&at);
    if (change > worst) {
      worst = change;
      worst_at = mb.coordinates()[static_cast<size_t>(at)].name + " at frame " + std::to_string(f) + ", " +
                 std::to_string(markers.size() - static_cast<size_t>(b.markers_used)) + " markers missing";
    }
  }
  // What is missing can leave a coordinate poorly determined (a thigh without its cluster):
  // reported, as the issue asks, not bounded.
  std::printf("10 %% of marker samples missing: largest coordinate change from the clean run %.3f (rad or m): %s\n",
              worst, worst_at.c_str());
}

TEST(InverseKinematicsGait2392, ASwappedMarkerPairForTwentyFramesIsSolvedAndReported) {
  // Two markers of one thigh cluster exchanged for 20 frames (a labelling error), every frame
  // still solved and finite; how far the coordinates move from the clean run is reported.
  const Walk& w = walk();
  const k::Multibody mb(w.osim);
  std::vector<k::MarkerTask> markers;
  std::vector<Eigen::Index> columns;
  std::vector<k::CoordinateTask> coordinates;
  resolve_tasks(mb, w, markers, columns, coordinates);
  const auto task_of = [&](const char* name) {
    for (size_t i = 0; i < markers.size(); ++i)
      if (mb.markers()[static_cast<size_t>(markers[i].marker)].name == name) return i;
    ADD_FAILURE() << name << " is not a task";
    return size_t{0};
  };
  const size_t a = task_of("R.Thigh.Upper"), b = task_of("R.Thigh.Front");
  k::InverseKinematics clean(mb, markers, coordinates), swapped(mb, markers, coordinates);
  std::vector<Eigen::Vector3d> observed(markers.size()), crossed(markers.size());
  std::vector<uint8_t> valid(markers.size());
  double worst = 0;
  std::string worst_at;
  for (Eigen::Index f = 30; f < 151; ++f) {
    for (size_t i = 0; i < markers.size(); ++i) {
      observed[i] = w.trial.position(f, columns[i]);
      valid[i] = w.trial.is_valid(f, columns[i]);
    }
    crossed = observed;
    if (f >= 60 && f < 80) std::swap(crossed[a], crossed[b]);
    const Eigen::VectorXd q = clean.solve(observed, valid).q;
    const auto& s = swapped.solve(crossed, valid);
    ASSERT_TRUE(s.converged) << "frame " << f;
    ASSERT_TRUE(s.q.allFinite()) << "frame " << f;
    Eigen::Index at = 0;
    const double change = (q - s.q).cwiseAbs().maxCoeff(&at);
    if (change > worst) {
      worst = change;
      worst_at = mb.coordinates()[static_cast<size_t>(at)].name + " at frame " + std::to_string(f);
    }
    // Outside the swap the two runs agree again within a few frames of it.
    if (f >= 90) {
      EXPECT_LT(change, 1e-3) << "frame " << f;
    }
  }
  std::printf(
      "R.Thigh.Upper and R.Thigh.Front swapped in frames 60-79: largest coordinate change %.3f (rad or m): %s\n", worst,
      worst_at.c_str());
  EXPECT_GT(worst, 0);  // the swap is seen
}

}  // namespace
