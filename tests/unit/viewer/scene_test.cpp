// The scene on the phantom model, no bus and no sockets: the model message comes first and
// matches the model; frame messages then carry exactly the items changed since the browser's
// previous message, at their newest values, with `skipped` counting the updates it missed;
// cursors are independent, a paused one gets only the model; new marker names or a new
// model revision resend the model and drop what no longer fits; samples that do not fit the
// model are refused with the right InputProblem and leave the scene unchanged.
#include "scene_test_support.hpp"

namespace {

TEST_F(viewer_scene, NothingBeforeAModel) {
  ClientCursor cursor;
  EXPECT_FALSE(scene.next_message(cursor));
  EXPECT_EQ(scene.revision(), 0u);
  EXPECT_EQ(scene.counters().models, 0u);
  scene.set_marker_names({"A", "B"});
  EXPECT_FALSE(scene.next_message(cursor)) << "marker names alone are no model";
}

TEST_F(viewer_scene, ModelMessageMatchesTheModel) {
  scene.set_model(model_);
  EXPECT_EQ(scene.revision(), model_.revision);
  EXPECT_EQ(scene.counters().models, 1u);
  ClientCursor cursor;
  const auto got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_TRUE(got->model);
  json& h = got->header();
  EXPECT_EQ(h["subject"], model_.subject);
  EXPECT_EQ(h["revision"], model_.revision);
  EXPECT_EQ(h["source"], model_.source);
  EXPECT_EQ(h["markers"], json::array());

  ASSERT_EQ(h["regions"].size(), model_.regions.size());
  for (size_t i = 0; i < model_.regions.size(); ++i) {
    const auto& r = model_.regions[i];
    const auto& j = h["regions"][i];
    EXPECT_EQ(j["name"], r.name);
    EXPECT_EQ(j["parent"], r.parent);
    const auto& q = r.rest_pose.rotation;
    EXPECT_EQ(j["rest"]["q"], (json{q.w(), q.x(), q.y(), q.z()}));
    const auto& t = r.rest_pose.translation;
    EXPECT_EQ(j["rest"]["t"], (json{t.x(), t.y(), t.z()}));
  }

  ASSERT_EQ(h["meshes"].size(), model_.meshes.size());
  std::set<std::string> kinds;
  for (size_t i = 0; i < model_.meshes.size(); ++i) {
    const auto& part = model_.meshes[i];
    const auto& j = h["meshes"][i];
    SCOPED_TRACE(part.name);
    EXPECT_EQ(j["name"], part.name);
    EXPECT_EQ(j["region"], part.region);
    EXPECT_EQ(j["kind"], part.kind == model::PartKind::muscle ? "muscle" : "bone");
    kinds.insert(j["kind"].get<std::string>());
    const auto vertices = got->parsed.floats(j["vertices"]);
    ASSERT_EQ(vertices.size(), 3 * static_cast<size_t>(part.mesh.vertex_count()));
    for (Eigen::Index v = 0; v < part.mesh.vertex_count(); ++v)
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(vertices[3 * v + k], static_cast<float>(part.mesh.vertices(v, k))) << v << "," << k;
    const auto triangles = got->parsed.indices(j["triangles"]);
    ASSERT_EQ(triangles.size(), 3 * static_cast<size_t>(part.mesh.triangle_count()));
    for (Eigen::Index t = 0; t < part.mesh.triangle_count(); ++t)
      for (int k = 0; k < 3; ++k)
        ASSERT_EQ(triangles[3 * t + k], static_cast<uint32_t>(part.mesh.triangles(t, k))) << t << "," << k;
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"bone", "muscle"}));

  ASSERT_EQ(h["muscles"].size(), model_.muscles.size());
  for (size_t i = 0; i < model_.muscles.size(); ++i) {
    const auto& mu = model_.muscles[i];
    const auto& j = h["muscles"][i];
    EXPECT_EQ(j["name"], mu.name);
    EXPECT_EQ(j["mesh"], mu.mesh_part);
    EXPECT_EQ(j["origin"], mu.origin_region);
    EXPECT_EQ(j["insertion"], mu.insertion_region);
    ASSERT_EQ(j["lines"].size(), mu.lines.size());
    for (size_t l = 0; l < mu.lines.size(); ++l) EXPECT_EQ(j["lines"][l], mu.lines[l].name);
    EXPECT_EQ(j["fibre_count"], mu.fibre_count);
    EXPECT_EQ(j["fibre_segments"], mu.fibre_segments);
  }

  ASSERT_EQ(h["joints"].size(), model_.joints.size());
  for (size_t i = 0; i < model_.joints.size(); ++i) {
    const auto& jt = model_.joints[i];
    const auto& j = h["joints"][i];
    EXPECT_EQ(j["name"], jt.name);
    EXPECT_EQ(j["parent"], jt.parent_region);
    EXPECT_EQ(j["child"], jt.child_region);
    ASSERT_EQ(j["coordinates"].size(), jt.coordinates.size());
    for (size_t c = 0; c < jt.coordinates.size(); ++c) EXPECT_EQ(j["coordinates"][c], jt.coordinates[c].name);
  }

  // Nothing more until a sample comes.
  EXPECT_FALSE(scene.next_message(cursor));
  EXPECT_FALSE(scene.next_message(cursor));
  // Another browser gets the very same model message.
  ClientCursor other;
  const auto again = scene.next_message(other);
  ASSERT_TRUE(again);
  EXPECT_TRUE(again->model);
  EXPECT_EQ(*again->bytes, *got->bytes);
}

TEST_F(viewer_scene, FrameCarriesExactlyTheItemsApplied) {
  ClientCursor cursor;
  start(cursor);
  const auto v0 = scene.version();
  const auto mesh = s.mesh(muscle(0), 5);
  const auto fibres = s.fibres(muscle(0), 6);
  const auto lines0 = s.lines(muscle(0), 4);
  const auto lines1 = s.lines(muscle(1), 3);
  const auto poses = s.poses(7);
  const auto joints = s.joints(2);
  auto markers = s.markers(1, 3);
  markers.valid[1] = false;
  markers.positions[3] = 5;  // an occluded marker's position is meaningless
  markers.positions[4] = 6;
  markers.positions[5] = 7;
  scene.apply(mesh);
  scene.apply(fibres);
  scene.apply(lines0);
  scene.apply(lines1);
  scene.apply(poses);
  scene.apply(joints);
  scene.apply(markers);
  EXPECT_GT(scene.version(), v0);
  EXPECT_EQ(scene.counters().applied, 7u);

  const auto got = next(scene, cursor);
  ASSERT_TRUE(got);
  ASSERT_FALSE(got->model);
  json& h = got->header();
  EXPECT_EQ(items_of(h), (std::set<std::string>{"poses", "joints", "markers", "lines", "meshes", "fibres"}));
  EXPECT_EQ(h["revision"], model_.revision);
  EXPECT_EQ(h["skipped"], 0);
  // The top frame and stamp are the newest item's (the poses, frame 7).
  EXPECT_EQ(h["frame"], 7);
  EXPECT_DOUBLE_EQ(h["source_stamp_ms"].get<double>(), Samples::stamp_ns(7) * 1e-6);
  EXPECT_TRUE(h["sent_ms"].is_number());
  EXPECT_GT(h["sent_ms"].get<double>(), 1.6e12);

  // Poses: every region, as applied.
  ASSERT_EQ(h["poses"]["regions"].size(), model_.regions.size());
  EXPECT_EQ(h["poses"]["frame"], 7);
  EXPECT_DOUBLE_EQ(h["poses"]["source_stamp_ms"].get<double>(), Samples::stamp_ns(7) * 1e-6);
  for (size_t i = 0; i < model_.regions.size(); ++i) {
    const auto& r = h["poses"]["regions"][i];
    EXPECT_EQ(r["name"], poses.poses[i].region);
    EXPECT_EQ(r["q"], (json{1, 0, 0, 0}));
    EXPECT_EQ(r["t"], (json{0.01 * double(7), 0.0, 0.5}));
    EXPECT_EQ(r["quality"], "degraded");
    EXPECT_DOUBLE_EQ(r["residual_rms"].get<double>(), 0.004);
  }
  // Joints.
  ASSERT_EQ(h["joints"]["joints"].size(), 1u);
  EXPECT_EQ(h["joints"]["frame"], 2);
  EXPECT_EQ(h["joints"]["joints"][0]["name"], "hip_r");
  EXPECT_EQ(h["joints"]["joints"][0]["coordinates"], (json{0.31, -0.02, 0.05 * double(2)}));
  // Markers: the occluded one is 0 with valid 0.
  EXPECT_EQ(h["markers"]["frame"], 1);
  const auto positions = got->parsed.floats(h["markers"]["positions"]);
  const std::vector<float> expected_positions = {
      markers.positions[0], markers.positions[1], markers.positions[2], 0, 0, 0,
      markers.positions[6], markers.positions[7], markers.positions[8]};
  EXPECT_EQ(positions, expected_positions);
  EXPECT_EQ(got->parsed.flags(h["markers"]["valid"]), (std::vector<uint8_t>{1, 0, 1}));
  // Lines of both muscles.
  EXPECT_EQ(muscles_of(h, "lines"), (std::set<std::string>{muscle(0), muscle(1)}));
  for (const auto* sample : {&lines0, &lines1}) {
    const json* item = find_muscle_item(h, "lines", sample->muscle);
    ASSERT_NE(item, nullptr);
    EXPECT_EQ((*item)["frame"], sample->header.frame_index);
    ASSERT_EQ((*item)["lines"].size(), 1u);
    const auto& l = (*item)["lines"][0];
    EXPECT_EQ(l["name"], sample->lines[0].name);
    EXPECT_DOUBLE_EQ(l["length"].get<double>(), sample->lines[0].length);
    EXPECT_EQ(l["wrapped"], true);
    std::vector<float> xyz;
    for (const auto& p : sample->lines[0].points)
      for (double c : {p.x, p.y, p.z}) xyz.push_back(static_cast<float>(c));
    EXPECT_EQ(got->parsed.floats(l["points"]), xyz);
  }
  // The surface.
  ASSERT_EQ(muscles_of(h, "meshes"), std::set<std::string>{muscle(0)});
  const auto& m = h["meshes"][0];
  EXPECT_EQ(m["frame"], 5);
  EXPECT_EQ(got->parsed.floats(m["vertices"]), mesh.vertices);
  EXPECT_DOUBLE_EQ(m["volume_error_percent"].get<double>(), 0.125);
  EXPECT_EQ(m["penetrating_vertices"], 3);
  // The fibres.
  ASSERT_EQ(muscles_of(h, "fibres"), std::set<std::string>{muscle(0)});
  const auto& f = h["fibres"][0];
  EXPECT_EQ(f["frame"], 6);
  EXPECT_EQ(f["fibre_count"], 4);
  EXPECT_EQ(f["segment_count"], 3);
  EXPECT_EQ(got->parsed.floats(f["points"]), fibres.points);
  EXPECT_EQ(got->parsed.floats(f["lengths"]), fibres.lengths);
  EXPECT_EQ(got->parsed.floats(f["rest_lengths"]), fibres.rest_lengths);

  // Nothing changed since.
  EXPECT_FALSE(scene.next_message(cursor));

  // Only what changed since, at its newest value.
  const auto fibres2 = s.fibres(muscle(0), 8);
  scene.apply(fibres2);
  auto later = next(scene, cursor);
  ASSERT_TRUE(later);
  EXPECT_EQ(items_of(later->header()), std::set<std::string>{"fibres"});
  EXPECT_EQ(muscles_of(later->header(), "fibres"), std::set<std::string>{muscle(0)});
  EXPECT_EQ(later->header()["frame"], 8);
  EXPECT_EQ(later->parsed.floats(later->header()["fibres"][0]["lengths"]), fibres2.lengths);
  EXPECT_EQ(later->header()["skipped"], 0);
  EXPECT_FALSE(scene.next_message(cursor));

  scene.apply(s.lines(muscle(2), 9));
  scene.apply(s.joints(9));
  later = next(scene, cursor);
  ASSERT_TRUE(later);
  EXPECT_EQ(items_of(later->header()), (std::set<std::string>{"lines", "joints"}));
  EXPECT_EQ(muscles_of(later->header(), "lines"), std::set<std::string>{muscle(2)});
  EXPECT_FALSE(scene.next_message(cursor));
}

TEST_F(viewer_scene, SkippedCountsTheUpdatesACursorMissed) {
  ClientCursor cursor;
  start(cursor);
  scene.apply(s.poses(1));
  scene.apply(s.fibres(muscle(0), 1));
  auto got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->header()["skipped"], 0);

  // Poses 2, 3, 4 and fibres 2, 3 while the browser was busy: it gets 4 and 3, and the
  // three samples it never saw are counted.
  for (uint64_t f : {2, 3, 4}) scene.apply(s.poses(f));
  for (uint64_t f : {2, 3}) scene.apply(s.fibres(muscle(0), f));
  got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->header()["skipped"], 3);
  EXPECT_EQ(got->header()["poses"]["frame"], 4);
  EXPECT_EQ(got->header()["fibres"][0]["frame"], 3);
  EXPECT_EQ(got->header()["frame"], 4);

  // One update each: nothing skipped.
  scene.apply(s.poses(5));
  got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->header()["skipped"], 0);
}

TEST_F(viewer_scene, CursorsAreIndependent) {
  ClientCursor a, b;
  start(a);
  scene.apply(s.poses(1));
  auto got = next(scene, a);
  ASSERT_TRUE(got);
  EXPECT_EQ(items_of(got->header()), std::set<std::string>{"poses"});
  scene.apply(s.joints(2));
  got = next(scene, a);
  ASSERT_TRUE(got);
  EXPECT_EQ(items_of(got->header()), std::set<std::string>{"joints"});
  EXPECT_FALSE(scene.next_message(a));

  // b arrives late: the model, then everything at its newest value.
  got = next(scene, b);
  ASSERT_TRUE(got);
  EXPECT_TRUE(got->model);
  got = next(scene, b);
  ASSERT_TRUE(got);
  EXPECT_EQ(items_of(got->header()), (std::set<std::string>{"poses", "joints"}));
  EXPECT_EQ(got->header()["skipped"], 0);
  EXPECT_FALSE(scene.next_message(b));

  // a reading does not consume b's updates, and the other way round.
  scene.apply(s.poses(3));
  got = next(scene, b);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->header()["poses"]["frame"], 3);
  EXPECT_FALSE(scene.next_message(b));
  got = next(scene, a);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->header()["poses"]["frame"], 3);
  EXPECT_FALSE(scene.next_message(a));

  // "model" from a browser (its generation reset) resends the model to it alone, then all.
  a.model_generation = 0;
  got = next(scene, a);
  ASSERT_TRUE(got);
  EXPECT_TRUE(got->model);
  got = next(scene, a);
  ASSERT_TRUE(got);
  EXPECT_EQ(items_of(got->header()), (std::set<std::string>{"poses", "joints"}));
  EXPECT_FALSE(scene.next_message(b));
}

TEST_F(viewer_scene, PausedCursorGetsTheModelButNoFrames) {
  ClientCursor cursor;
  cursor.paused = true;
  scene.set_model(model_);
  scene.apply(s.poses(1));
  auto got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_TRUE(got->model) << "the model still comes";
  EXPECT_FALSE(scene.next_message(cursor));
  scene.apply(s.poses(2));
  scene.apply(s.joints(2));
  EXPECT_FALSE(scene.next_message(cursor));

  cursor.paused = false;
  got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_EQ(items_of(got->header()), (std::set<std::string>{"poses", "joints"}));
  EXPECT_EQ(got->header()["poses"]["frame"], 2);
  EXPECT_FALSE(scene.next_message(cursor));

  // Paused after some frames: on resume the newest values, with the missed updates counted.
  cursor.paused = true;
  for (uint64_t f : {3, 4, 5}) scene.apply(s.poses(f));
  EXPECT_FALSE(scene.next_message(cursor));
  // A new model still reaches a paused browser.
  scene.set_marker_names({"A"});
  got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_TRUE(got->model);
  EXPECT_EQ(got->header()["markers"], (json{"A"}));
  EXPECT_FALSE(scene.next_message(cursor));
  cursor.paused = false;
  got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->header()["poses"]["frame"], 5);
}

TEST_F(viewer_scene, ResumeCountsWhatWasMissed) {
  ClientCursor cursor;
  start(cursor);
  scene.apply(s.poses(1));
  ASSERT_TRUE(next(scene, cursor));
  cursor.paused = true;
  for (uint64_t f : {2, 3, 4}) scene.apply(s.poses(f));
  EXPECT_FALSE(scene.next_message(cursor));
  cursor.paused = false;
  const auto got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->header()["poses"]["frame"], 4);
  EXPECT_EQ(got->header()["skipped"], 2);
}

TEST_F(viewer_scene, MarkerNamesResendTheModelAndDropOldMarkerFrames) {
  ClientCursor cursor;
  start(cursor);
  scene.apply(s.poses(1));
  scene.apply(s.markers(1, 2));
  ASSERT_TRUE(next(scene, cursor));
  EXPECT_EQ(scene.frame_of("markers"), 1u);

  scene.set_marker_names({"RASI", "LASI", "RPSI"});
  auto got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_TRUE(got->model);
  EXPECT_EQ(got->header()["markers"], (json{"RASI", "LASI", "RPSI"}));
  EXPECT_EQ(got->header()["revision"], model_.revision);
  EXPECT_FALSE(scene.frame_of("markers")) << "a frame of two markers does not fit three names";
  // After the model, the items still there (the poses), not the dropped marker frame.
  got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_EQ(items_of(got->header()), std::set<std::string>{"poses"});
  EXPECT_FALSE(scene.next_message(cursor));

  // Marker frames must now have three markers.
  EXPECT_THROW(
      {
        try {
          scene.apply(s.markers(2, 2));
        } catch (const InputError& e) {
          EXPECT_EQ(e.problem(), InputProblem::bad_sample);
          throw;
        }
      },
      InputError);
  EXPECT_FALSE(scene.next_message(cursor));
  scene.apply(s.markers(3, 3));
  got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_EQ(items_of(got->header()), std::set<std::string>{"markers"});
  EXPECT_EQ(got->parsed.floats(got->header()["markers"]["positions"]).size(), 9u);

  // The same names again change nothing.
  const auto v = scene.version();
  scene.set_marker_names({"RASI", "LASI", "RPSI"});
  EXPECT_EQ(scene.version(), v);
  EXPECT_FALSE(scene.next_message(cursor));
  EXPECT_EQ(scene.frame_of("markers"), 3u);
}

TEST_F(viewer_scene, MarkerNamesBeforeTheModelGoWithIt) {
  scene.set_marker_names({"A", "B"});
  scene.set_model(model_);
  ClientCursor cursor;
  const auto got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->header()["markers"], (json{"A", "B"}));
}

TEST_F(viewer_scene, NewRevisionResendsTheModelAndDropsTheItems) {
  ClientCursor cursor;
  start(cursor);
  scene.apply(s.poses(1));
  scene.apply(s.joints(1));
  scene.apply(s.markers(1));
  scene.apply(s.lines(muscle(0), 1));
  scene.apply(s.mesh(muscle(0), 1));
  scene.apply(s.fibres(muscle(0), 1));
  ASSERT_TRUE(next(scene, cursor));

  auto next_model = model::make_phantom_model({.revision = model_.revision + 1});
  scene.set_model(next_model);
  EXPECT_EQ(scene.revision(), model_.revision + 1);
  EXPECT_EQ(scene.counters().models, 2u);
  auto got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_TRUE(got->model);
  EXPECT_EQ(got->header()["revision"], model_.revision + 1);
  EXPECT_FALSE(scene.next_message(cursor)) << "the items of the old revision are gone";
  for (const auto& key : std::vector<std::string>{"poses", "joints", "markers", "lines/" + muscle(0),
                                                  "meshes/" + muscle(0), "fibres/" + muscle(0)})
    EXPECT_FALSE(scene.frame_of(key)) << key;

  // Samples of the old revision are refused, of the new one taken.
  try {
    scene.apply(s.poses(2));
    ADD_FAILURE() << "a sample of the old revision was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problem(), InputProblem::stale_revision);
  }
  EXPECT_FALSE(scene.next_message(cursor));
  const Samples s2{next_model};
  scene.apply(s2.poses(3));
  got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_FALSE(got->model);
  EXPECT_EQ(got->header()["revision"], model_.revision + 1);
  EXPECT_EQ(items_of(got->header()), std::set<std::string>{"poses"});
}

TEST_F(viewer_scene, OccludedAndNonFiniteMarkersAreSentAsZeroAndInvalid) {
  ClientCursor cursor;
  start(cursor);
  wire::MarkerFrame markers{.subject = model_.subject,
                            .header = s.header(1),
                            .positions = {1, 2, 3, nanf, nanf, nanf, 4, inff, 6, 7, 8, 9},
                            .valid = {true, false, true, false}};
  scene.apply(markers);
  const auto got = next(scene, cursor);
  ASSERT_TRUE(got);
  const auto& j = got->header()["markers"];
  EXPECT_EQ(j["positions"]["count"], 12);
  EXPECT_EQ(j["valid"]["count"], 4);
  // The occluded markers and the one with an infinite coordinate are invalid and sent as 0,
  // so nothing non-finite reaches the page.
  EXPECT_EQ(got->parsed.floats(j["positions"]), (std::vector<float>{1, 2, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(got->parsed.flags(j["valid"]), (std::vector<uint8_t>{1, 0, 0, 0}));
}

TEST_F(viewer_scene, PosesOfRegionsTheModelLacksAreLeftOut) {
  ClientCursor cursor;
  start(cursor);
  auto poses = s.poses(1);
  poses.poses.push_back({.region = "tibia_r", .transform = {.q = {1, 0, 0, 0}, .t = {0, 0, 0}}});
  scene.apply(poses);
  const auto got = next(scene, cursor);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->header()["poses"]["regions"].size(), model_.regions.size());
}

TEST_F(viewer_scene, FrameOf) {
  ClientCursor cursor;
  start(cursor);
  EXPECT_FALSE(scene.frame_of("poses"));
  scene.apply(s.poses(11));
  scene.apply(s.joints(12));
  scene.apply(s.markers(13));
  scene.apply(s.lines(muscle(0), 14));
  scene.apply(s.mesh(muscle(1), 15));
  scene.apply(s.fibres(muscle(2), 16));
  EXPECT_EQ(scene.frame_of("poses"), 11u);
  EXPECT_EQ(scene.frame_of("joints"), 12u);
  EXPECT_EQ(scene.frame_of("markers"), 13u);
  EXPECT_EQ(scene.frame_of("lines/" + muscle(0)), 14u);
  EXPECT_EQ(scene.frame_of("meshes/" + muscle(1)), 15u);
  EXPECT_EQ(scene.frame_of("fibres/" + muscle(2)), 16u);
  EXPECT_FALSE(scene.frame_of("lines/" + muscle(1)));
  EXPECT_FALSE(scene.frame_of("meshes/" + muscle(0)));
  EXPECT_FALSE(scene.frame_of("nothing"));
  scene.apply(s.poses(20));
  EXPECT_EQ(scene.frame_of("poses"), 20u);
}

}  // namespace
