// The viewer bridge in-process, across vendors: the phantom model and per-frame samples are
// published on one vendor, the bridge (bus side + HTTP/WebSocket server on loopback) runs on the
// other, and WebSocket clients stand in for browsers. The model comes once, then frame messages
// carry only what changed; a browser that stops reading gets the newest frame when it reads
// again, with nothing queued for it meanwhile; garbage from a browser, a model whose mesh
// arrays are inconsistent and frames for an unknown muscle are logged and ignored.
#include "viewer_test_support.hpp"

namespace {

using namespace msk::testing;
using namespace msk;

TEST_P(ViewerOnBus, ModelOnceThenOnlyWhatChanged) {
  const auto model = model::make_phantom_model();
  start_bridge();
  publish_model(model);
  ASSERT_TRUE(wait_until([&] { return scene.revision() == model.revision; }, kWait));
  viewer::ViewerClient browser("127.0.0.1", server->port());
  const auto first = next_parsed(browser);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->header["type"], "model");
  EXPECT_EQ(first->header["subject"], model.subject);
  ASSERT_EQ(first->header["meshes"].size(), model.meshes.size());
  // The mesh arrays are the model's, as floats.
  const auto& mesh0 = first->header["meshes"][0];
  const auto* part = model.find_mesh(mesh0["name"].get<std::string>());
  ASSERT_NE(part, nullptr);
  const auto vertices = first->floats(mesh0["vertices"]);
  ASSERT_EQ(vertices.size(), 3 * static_cast<size_t>(part->mesh.vertex_count()));
  EXPECT_FLOAT_EQ(vertices[4], static_cast<float>(part->mesh.vertices(1, 1)));
  EXPECT_EQ(first->indices(mesh0["triangles"]).size(), 3 * static_cast<size_t>(part->mesh.triangle_count()));

  // Frame 1: every item.
  FramePublisher pub(writer_side());
  ASSERT_TRUE(pub.wait_for_bridge(kWait));
  pub.publish_all(model, 1);
  std::set<std::string> seen;
  const auto all_items = 3 + 3 * model.muscles.size();
  std::vector<viewer::ParsedMessage> frames;
  ASSERT_TRUE(receive_until(browser, frames,
                            [&](const viewer::ParsedMessage& m) {
                              for (const char* key : {"poses", "joints", "markers"})
                                if (m.header.contains(key)) seen.insert(key);
                              for (const char* key : {"lines", "meshes", "fibres"})
                                if (m.header.contains(key))
                                  for (const auto& item : m.header[key])
                                    seen.insert(std::string(key) + "/" + item["muscle"].get<std::string>());
                              return seen.size() == all_items;
                            }))
      << seen.size() << " of " << all_items << " items seen";
  // A fibre set's arrays arrive as published.
  const auto& muscle = model.muscles.front();
  const auto fibres = pub.fibre_set(model, muscle, 1);
  bool checked = false;
  for (const auto& m : frames)
    for (const auto& f : m.header.value("fibres", nlohmann::json::array()))
      if (f["muscle"] == muscle.name) {
        EXPECT_EQ(m.floats(f["points"]), fibres.points);
        EXPECT_EQ(m.floats(f["lengths"]), fibres.lengths);
        EXPECT_EQ(f["fibre_count"], fibres.fibre_count);
        checked = true;
      }
  EXPECT_TRUE(checked);

  // Frame 2: only the first muscle's fibres change, so only they come.
  pub.fibres.write(pub.fibre_set(model, muscle, 2));
  frames.clear();
  ASSERT_TRUE(receive_until(browser, frames, [](const viewer::ParsedMessage& m) { return m.header["frame"] == 2; }));
  const auto& last = frames.back().header;
  EXPECT_EQ(last["type"], "frame");
  ASSERT_TRUE(last.contains("fibres"));
  EXPECT_EQ(last["fibres"].size(), 1u);
  for (const char* key : {"poses", "joints", "markers", "lines", "meshes"}) EXPECT_FALSE(last.contains(key)) << key;
  EXPECT_NEAR(last["source_stamp_ms"].get<double>(), pub.stamp_ns(2) * 1e-6, 1e-3);
  // The model came once.
  EXPECT_EQ(server->counters().models_sent, 1u);
}

TEST_P(ViewerOnBus, SlowBrowserGetsTheNewestFrameAndNothingQueues) {
  const auto model = big_muscle_model(40000);  // 480 KB per surface
  const auto client = browser_on(model, {.send_buffer_bytes = 64 * 1024}, {.receive_buffer_bytes = 64 * 1024});
  auto& browser = *client;
  browser.pause_reading();
  FramePublisher pub(writer_side());
  ASSERT_TRUE(pub.wait_for_bridge(kWait));
  const auto& muscle = model.muscles.front();
  const uint64_t frames = 200;  // 96 MB of surfaces
  for (uint64_t f = 1; f <= frames; ++f) pub.meshes.write(pub.mesh_sample(model, muscle, f));
  const auto key = "meshes/" + muscle.name;
  ASSERT_TRUE(wait_until([&] { return scene.frame_of(key) == frames; }, kWait));
  // While the browser does not read, the bridge has written only what the kernel buffers took
  // (a few surfaces); the rest was never queued.
  const auto stalled = server->counters().messages_sent;
  EXPECT_LE(stalled, 12u) << "messages written to a browser that does not read";
  browser.resume_reading();
  std::vector<viewer::ParsedMessage> got;
  ASSERT_TRUE(receive_until(browser, got, [&](const viewer::ParsedMessage& m) { return m.header["frame"] == frames; }));
  EXPECT_LE(got.size(), 14u);
  uint64_t skipped = 0;
  for (const auto& m : got) skipped += m.header["skipped"].get<uint64_t>();
  std::printf("%llu of %llu surfaces written while the browser did not read; %zu received after, %llu skipped\n",
              static_cast<unsigned long long>(stalled), static_cast<unsigned long long>(frames), got.size(),
              static_cast<unsigned long long>(skipped));
  // Surfaces the bridge took but replaced by newer ones before this browser got them (the bus
  // reader's short history drops more before the bridge takes them).
  EXPECT_GT(skipped, 0u);
  // The newest surface arrived whole.
  EXPECT_EQ(got.back().floats(got.back().header["meshes"][0]["vertices"]),
            pub.mesh_sample(model, muscle, frames).vertices);
}

TEST_P(ViewerOnBus, RateCommandGathersItemsIntoFewerMessages) {
  const auto model = model::make_phantom_model();
  const auto client = browser_on(model);
  auto& browser = *client;
  browser.send_text("rate 2");
  FramePublisher pub(writer_side());
  ASSERT_TRUE(pub.wait_for_bridge(kWait));
  const auto start = std::chrono::steady_clock::now();
  const uint64_t frames = 30;
  for (uint64_t f = 1; f <= frames; ++f) pub.publish_all(model, f);
  std::vector<viewer::ParsedMessage> got;
  ASSERT_TRUE(receive_until(browser, got, [&](const viewer::ParsedMessage& m) {
    return m.header.contains("fibres") && m.header["frame"] == frames &&
           m.header["fibres"].size() == model.muscles.size();
  }));
  // At 2 messages a second: one at once, then one per half second at most.
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LE(static_cast<double>(got.size()), 2 + 2 * elapsed) << got.size() << " messages in " << elapsed << " s";
  // Every item reached the browser at its newest value: each muscle's fibres of the last frame.
  EXPECT_EQ(got.back().header["fibres"].size(), model.muscles.size());
}

TEST_P(ViewerOnBus, BadInputIsLoggedAndIgnored) {
  const auto model = model::make_phantom_model();
  const auto client = browser_on(model);
  auto& browser = *client;
  FramePublisher pub(writer_side());
  ASSERT_TRUE(pub.wait_for_bridge(kWait));
  const auto& muscle = model.muscles.front();

  // Garbage from a browser: text that is no command, and a binary message.
  browser.send_text("{\"hello\": [1, 2, \x01\x02");
  browser.send_binary(std::string(300, '\xff'));
  ASSERT_TRUE(wait_until([&] { return server->counters().bad_browser_messages == 2; }, kWait));
  // Bytes outside WebSocket framing from a second browser end its connection only.
  viewer::ViewerClient vandal("127.0.0.1", server->port());
  ASSERT_TRUE(next_parsed(vandal));
  vandal.send_raw("GET / HTTP/1.1\r\n\r\n\x00\x01 garbage");
  ASSERT_TRUE(wait_until([&] { return vandal.closed(); }, kWait));
  // A frame for a muscle the model does not have, and a surface with too few vertices.
  auto stranger = pub.fibre_set(model, muscle, 1);
  stranger.muscle = "no_such_muscle";
  pub.fibres.write(stranger);
  auto torn = pub.mesh_sample(model, muscle, 1);
  torn.vertices.resize(torn.vertices.size() - 3);
  pub.meshes.write(torn);
  // A new revision whose mesh arrays do not fit together: rejected, the old model stays.
  pub.publish_torn_revision(model);
  const auto refused = [&](viewer::InputProblem p) {
    const auto r = scene.counters().refused;
    return r.count(p) ? r.at(p) : 0;
  };
  ASSERT_TRUE(wait_until(
      [&] {
        return refused(viewer::InputProblem::unknown_muscle) == 1 && refused(viewer::InputProblem::bad_sample) == 1 &&
               bridge->counters().rejected_parts >= 1;
      },
      kWait));
  const auto counts = problems.counts();
  EXPECT_EQ(counts.at("browser message"), 2u);
  EXPECT_GE(counts.at("browser connection"), 1u);
  EXPECT_EQ(counts.at("unknown muscle"), 1u);
  EXPECT_EQ(counts.at("bad sample"), 1u);
  EXPECT_GE(counts.at("model part rejected"), 1u);
  EXPECT_EQ(scene.revision(), model.revision);

  // The bridge keeps serving: the first browser gets the next good frame.
  pub.fibres.write(pub.fibre_set(model, muscle, 2));
  std::vector<viewer::ParsedMessage> got;
  ASSERT_TRUE(receive_until(browser, got, [](const viewer::ParsedMessage& m) { return m.header["frame"] == 2; }));
  EXPECT_FALSE(browser.closed());
  // And a new browser is served the model.
  viewer::ViewerClient late("127.0.0.1", server->port());
  const auto m = next_parsed(late);
  ASSERT_TRUE(m);
  EXPECT_EQ(m->header["revision"], model.revision);
}

TEST_P(ViewerOnBus, ServesThePageAndItsStatus) {
  const auto model = model::make_phantom_model();
  start_bridge();
  publish_model(model);
  ASSERT_TRUE(wait_until([&] { return scene.revision() == model.revision; }, kWait));
  const auto port = server->port();
  const auto page = viewer::http_get("127.0.0.1", port, "/?render=always");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_NE(page.body.find("<title>test</title>"), std::string::npos);
  // Outside the web root, or not there: 404, and the server goes on.
  EXPECT_EQ(viewer::http_get("127.0.0.1", port, "/../../etc/passwd").status, 404);
  EXPECT_EQ(viewer::http_get("127.0.0.1", port, "/missing.js").status, 404);
  const auto status = viewer::http_get("127.0.0.1", port, "/status.json");
  ASSERT_EQ(status.status, 200);
  const auto json = nlohmann::json::parse(status.body);
  EXPECT_EQ(json["scene"]["revision"], model.revision);
  EXPECT_EQ(json["server"]["http_errors"], 2);
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, ViewerOnBus, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
