// The scene refusing samples: frames before a model, of another revision or subject, of a
// muscle the model does not have, or whose arrays do not fit the model, each with the right
// InputProblem, leaving the scene unchanged; names that are not UTF-8 do not break frames.
#include "scene_test_support.hpp"

namespace {

using viewer_scene_input = viewer_scene;

TEST_F(viewer_scene_input, CountRefusedAndProblemNames) {
  scene.count_refused(InputProblem::bad_sample);
  scene.count_refused(InputProblem::bad_sample);
  scene.count_refused(InputProblem::no_model);
  const auto c = scene.counters();
  EXPECT_EQ(c.refused.at(InputProblem::bad_sample), 2u);
  EXPECT_EQ(c.refused.at(InputProblem::no_model), 1u);
  EXPECT_EQ(c.refused.count(InputProblem::stale_revision), 0u);
  EXPECT_STREQ(msk::viewer::to_string(InputProblem::no_model), "no model");
  EXPECT_STREQ(msk::viewer::to_string(InputProblem::stale_revision), "stale revision");
  EXPECT_STREQ(msk::viewer::to_string(InputProblem::unknown_muscle), "unknown muscle");
  EXPECT_STREQ(msk::viewer::to_string(InputProblem::bad_sample), "bad sample");
}

/// One refused sample: how to apply it and what it must be refused as.
struct Refusal {
  std::string what;
  InputProblem problem;
  std::function<void(Scene&)> apply;
  std::vector<std::string> named = {};  ///< strings the error's text must hold
};

/// Applies each of `cases`, expecting its InputError, and checks that the scene did not move.
void expect_refused(Scene& scene, ClientCursor& cursor, const std::vector<Refusal>& cases) {
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    const auto version = scene.version();
    const auto counters = scene.counters();
    const std::vector<std::string> keys = {"poses", "joints", "markers"};
    std::vector<std::optional<uint64_t>> frames;
    for (const auto& k : keys) frames.push_back(scene.frame_of(k));
    try {
      c.apply(scene);
      ADD_FAILURE() << "taken";
    } catch (const InputError& e) {
      EXPECT_EQ(e.problem(), c.problem) << e.what();
      for (const auto& s : c.named) EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << e.what();
    }
    EXPECT_EQ(scene.version(), version);
    EXPECT_EQ(scene.counters().applied, counters.applied);
    EXPECT_EQ(scene.counters().refused, counters.refused) << "apply does not count refusals itself";
    for (size_t i = 0; i < keys.size(); ++i) EXPECT_EQ(scene.frame_of(keys[i]), frames[i]) << keys[i];
    EXPECT_FALSE(scene.next_message(cursor)) << "nothing new to send";
  }
}

TEST_F(viewer_scene_input, FramesBeforeAModelAreRefused) {
  ClientCursor cursor;
  const auto m = muscle(0);
  expect_refused(
      scene, cursor,
      {{"poses", InputProblem::no_model, [&](Scene& sc) { sc.apply(s.poses(1)); }, {"motion/regions"}},
       {"joints", InputProblem::no_model, [&](Scene& sc) { sc.apply(s.joints(1)); }, {"motion/joints"}},
       {"markers", InputProblem::no_model, [&](Scene& sc) { sc.apply(s.markers(1)); }, {"motion/markers"}},
       {"lines", InputProblem::no_model, [&](Scene& sc) { sc.apply(s.lines(m, 1)); }, {"muscle/lines", m}},
       {"mesh", InputProblem::no_model, [&](Scene& sc) { sc.apply(s.mesh(m, 1)); }, {"muscle/mesh", m}},
       {"fibres", InputProblem::no_model, [&](Scene& sc) { sc.apply(s.fibres(m, 1)); }, {"muscle/fibres", m}}});
  EXPECT_EQ(scene.counters().applied, 0u);
}

TEST_F(viewer_scene_input, FramesOfAnotherRevisionOrSubjectAreRefused) {
  ClientCursor cursor;
  start(cursor);
  const auto m = muscle(0);
  // Each sample with its header's revision moved, then with another subject.
  const auto revised = [](auto sample) {
    sample.header.model_revision += 1;
    return sample;
  };
  const auto other_subject = [](auto sample) {
    sample.subject = "someone_else";
    return sample;
  };
  const auto stale = InputProblem::stale_revision;
  expect_refused(
      scene, cursor,
      {{"poses revision", stale, [&](Scene& sc) { sc.apply(revised(s.poses(41))); }, {"motion/regions", "41"}},
       {"joints revision", stale, [&](Scene& sc) { sc.apply(revised(s.joints(1))); }},
       {"lines revision", stale, [&](Scene& sc) { sc.apply(revised(s.lines(m, 1))); }, {m}},
       {"mesh revision", stale, [&](Scene& sc) { sc.apply(revised(s.mesh(m, 1))); }, {m}},
       {"fibres revision", stale, [&](Scene& sc) { sc.apply(revised(s.fibres(m, 1))); }, {m}},
       {"poses subject", stale, [&](Scene& sc) { sc.apply(other_subject(s.poses(1))); }, {"someone_else"}},
       {"joints subject", stale, [&](Scene& sc) { sc.apply(other_subject(s.joints(1))); }, {"someone_else"}},
       {"lines subject", stale, [&](Scene& sc) { sc.apply(other_subject(s.lines(m, 1))); }},
       {"mesh subject", stale, [&](Scene& sc) { sc.apply(other_subject(s.mesh(m, 1))); }},
       {"fibres subject", stale, [&](Scene& sc) { sc.apply(other_subject(s.fibres(m, 1))); }}});
}

TEST_F(viewer_scene_input, MarkerFramesAreTakenWhateverTheirRevisionAndSubject) {
  // Raw mocap knows no model: a marker frame's revision and subject are not the model's, and
  // only its marker count is checked.
  ClientCursor cursor;
  start(cursor);
  auto markers = s.markers(5);
  markers.header.model_revision = 0;
  markers.subject = "vicon";
  scene.apply(markers);
  EXPECT_EQ(scene.frame_of("markers"), 5u);
  const auto got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_EQ(items_of(got->header()), std::set<std::string>{"markers"});
  EXPECT_EQ(got->header()["revision"], model_.revision);
}

TEST_F(viewer_scene_input, FramesOfUnknownMusclesAreRefused) {
  ClientCursor cursor;
  start(cursor);
  const auto unknown = [](auto sample) {
    sample.muscle = "no_such_muscle";
    return sample;
  };
  const auto u = InputProblem::unknown_muscle;
  expect_refused(scene, cursor,
                 {{"lines", u, [&](Scene& sc) { sc.apply(unknown(s.lines(muscle(0), 1))); }, {"no_such_muscle"}},
                  {"mesh", u, [&](Scene& sc) { sc.apply(unknown(s.mesh(muscle(0), 1))); }, {"no_such_muscle"}},
                  {"fibres", u, [&](Scene& sc) { sc.apply(unknown(s.fibres(muscle(0), 1))); }, {"no_such_muscle"}}});
}

TEST(viewer_scene_meshless, MeshOfAMuscleWithoutASurfaceIsRefused) {
  auto m = model::make_phantom_model();
  const Samples s{m};
  const auto mesh = s.mesh(m.muscles[0].name, 1);  // from the muscle's surface, before it goes
  m.muscles[0].mesh_part = "gone";
  Scene scene;
  scene.set_model(m);
  ClientCursor cursor;
  ASSERT_TRUE(scene.next_message(cursor));
  expect_refused(scene, cursor,
                 {{"mesh", InputProblem::unknown_muscle, [&](Scene& sc) { sc.apply(mesh); }, {m.muscles[0].name}}});
  // Its lines and fibres are still taken.
  scene.apply(s.lines(m.muscles[0].name, 1));
  EXPECT_EQ(scene.frame_of("lines/" + m.muscles[0].name), 1u);
}

TEST_F(viewer_scene_input, SamplesThatDoNotFitTheModelAreRefused) {
  ClientCursor cursor;
  start(cursor);
  scene.apply(s.poses(1));
  scene.apply(s.joints(1));
  scene.apply(s.markers(1));
  ASSERT_TRUE(next(scene, cursor));
  const auto m = muscle(0);
  const auto bad = InputProblem::bad_sample;
  const auto with = [](auto sample, auto change) {
    change(sample);
    return sample;
  };
  const auto mesh = [&](auto change) { return with(s.mesh(m, 2), change); };
  const auto fibres = [&](auto change) { return with(s.fibres(m, 2), change); };
  const auto poses = [&](auto change) { return with(s.poses(2), change); };
  const auto markers = [&](auto change) { return with(s.markers(2), change); };
  const auto lines = [&](auto change) { return with(s.lines(m, 2), change); };
  const auto joints = [&](auto change) { return with(s.joints(2), change); };
  using wire::DeformedMesh, wire::FibreSet, wire::RegionPoses, wire::MarkerFrame, wire::LineOfActionPaths,
      wire::JointCentres;
  expect_refused(
      scene, cursor,
      {
          {"one vertex short",
           bad,
           [&](Scene& sc) { sc.apply(mesh([](DeformedMesh& d) { d.vertices.resize(d.vertices.size() - 3); })); },
           {"muscle/mesh", m, "frame 2"}},
          {"one vertex more", bad,
           [&](Scene& sc) { sc.apply(mesh([](DeformedMesh& d) {
                              d.vertices.insert(d.vertices.end(), {1, 2, 3});
                            })); }},
          {"not whole vertices", bad,
           [&](Scene& sc) { sc.apply(mesh([](DeformedMesh& d) { d.vertices.pop_back(); })); }},
          {"no vertices", bad, [&](Scene& sc) { sc.apply(mesh([](DeformedMesh& d) { d.vertices.clear(); })); }},
          {"NaN vertex", bad, [&](Scene& sc) { sc.apply(mesh([](DeformedMesh& d) { d.vertices[7] = nanf; })); }},
          {"infinite vertex", bad,
           [&](Scene& sc) { sc.apply(mesh([](DeformedMesh& d) { d.vertices.back() = -inff; })); }},
          {"fibre points short",
           bad,
           [&](Scene& sc) { sc.apply(fibres([](FibreSet& f) { f.points.resize(f.points.size() - 3); })); },
           {"muscle/fibres", m}},
          {"fibre points for another segment count", bad,
           [&](Scene& sc) { sc.apply(fibres([](FibreSet& f) { f.segment_count = 4; })); }},
          {"fibre points for another fibre count", bad,
           [&](Scene& sc) { sc.apply(fibres([](FibreSet& f) { f.fibre_count = 3; })); }},
          {"huge segment count", bad,
           [&](Scene& sc) { sc.apply(fibres([](FibreSet& f) { f.segment_count = 0xffffffffu; })); }},
          {"lengths short", bad, [&](Scene& sc) { sc.apply(fibres([](FibreSet& f) { f.lengths.pop_back(); })); }},
          {"rest lengths long", bad,
           [&](Scene& sc) { sc.apply(fibres([](FibreSet& f) { f.rest_lengths.push_back(0.1f); })); }},
          {"NaN fibre point", bad, [&](Scene& sc) { sc.apply(fibres([](FibreSet& f) { f.points[5] = nanf; })); }},
          {"infinite length", bad, [&](Scene& sc) { sc.apply(fibres([](FibreSet& f) { f.lengths[0] = inff; })); }},
          {"NaN rest length", bad, [&](Scene& sc) { sc.apply(fibres([](FibreSet& f) { f.rest_lengths[3] = nanf; })); }},
          {"NaN pose rotation",
           bad,
           [&](Scene& sc) { sc.apply(poses([](RegionPoses& p) { p.poses.back().transform.q[2] = nan; })); },
           {"motion/regions", "frame 2"}},
          {"NaN pose translation", bad,
           [&](Scene& sc) { sc.apply(poses([](RegionPoses& p) { p.poses.front().transform.t[0] = nan; })); }},
          {"infinite pose translation", bad,
           [&](Scene& sc) {
             sc.apply(poses(
                 [](RegionPoses& p) { p.poses.front().transform.t[1] = std::numeric_limits<double>::infinity(); }));
           }},
          {"NaN residual", bad,
           [&](Scene& sc) { sc.apply(poses([](RegionPoses& p) { p.poses.front().residual_rms = nan; })); }},
          {"NaN joint coordinate", bad,
           [&](Scene& sc) { sc.apply(joints([](JointCentres& j) { j.joints[0].coordinates[1] = nan; })); }},
          {"NaN line point", bad,
           [&](Scene& sc) { sc.apply(lines([](LineOfActionPaths& l) { l.lines[0].points[1].y = nan; })); }},
          {"NaN line length", bad,
           [&](Scene& sc) { sc.apply(lines([](LineOfActionPaths& l) { l.lines[0].length = nan; })); }},
          {"marker positions short",
           bad,
           [&](Scene& sc) { sc.apply(markers([](MarkerFrame& f) { f.positions.pop_back(); })); },
           {"motion/markers"}},
          {"marker positions long", bad,
           [&](Scene& sc) {
             sc.apply(markers([](MarkerFrame& f) { f.positions.insert(f.positions.end(), 3, 0.f); }));
           }},
          {"marker valid long", bad,
           [&](Scene& sc) { sc.apply(markers([](MarkerFrame& f) { f.valid.push_back(true); })); }},
      });
  // The scene still takes good samples and sends only them.
  scene.apply(s.mesh(m, 3));
  const auto got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_EQ(items_of(got->header()), std::set<std::string>{"meshes"});
  EXPECT_EQ(got->header()["skipped"], 0);
}

TEST_F(viewer_scene_input, NamesThatAreNotUtf8DoNotBreakTheFrames) {
  // Joint and line names come from the bus unchecked; a frame must still be composed (the
  // names replaced or the sample refused), not next_message throwing with the browser's
  // cursor already moved past the other items of that frame.
  ClientCursor cursor;
  start(cursor);
  scene.apply(s.poses(1));
  auto joints = s.joints(1);
  joints.joints[0].joint = "hip\xff\xfe";
  try {
    scene.apply(joints);
  } catch (const InputError& e) {
    EXPECT_EQ(e.problem(), InputProblem::bad_sample);
  }
  std::optional<Got> got;
  ASSERT_NO_THROW(got = next(scene, cursor));
  ASSERT_TRUE(got);
  EXPECT_TRUE(got->header().contains("poses"));
}

}  // namespace
