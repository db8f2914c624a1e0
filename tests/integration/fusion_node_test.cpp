// The fusion service's bus node in-process, across vendors: a client publishes the phantom
// model, its marker set and the phantom walk; the node (other participant) publishes region
// poses and joint centres for every frame. Frames sent before the model are fused once it
// arrives; a model update switches revision between frames; a restarted node picks the model
// up from transient-local data; bad samples are reported and the stream keeps flowing.
#include <harness/bus_fixture.hpp>

#include <model_bus/model_bus.hpp>
#include <model/phantom.hpp>
#include <fusion_node/fusion_node.hpp>

#include <gtest/gtest.h>

#include <map>

namespace {

using namespace msk::testing;
using namespace msk;

using FusionNodeOnBus = BusPairTest;

wire::MarkerSet marker_set(const model::PhantomTrial& t) {
  return {.subject = "walk", .names = t.marker_names, .frame_rate_hz = t.rate_hz, .source = "phantom"};
}

wire::MarkerFrame marker_frame(const model::PhantomTrial& t, size_t f) {
  wire::MarkerFrame out{.subject = "walk", .header = {.frame_index = f, .source_stamp_ns = 0, .model_revision = 0}};
  for (size_t m = 0; m < t.marker_names.size(); ++m) {
    for (int k = 0; k < 3; ++k) out.positions.push_back(static_cast<float>(t.positions[f][m][k]));
    out.valid.push_back(t.valid[f][m]);
  }
  return out;
}

model::Pose pose_of(const wire::Pose& p) {
  return {Eigen::Quaterniond(p.q[0], p.q[1], p.q[2], p.q[3]), Eigen::Vector3d(p.t[0], p.t[1], p.t[2])};
}

// The client side: model, marker set and frames out; region poses and joint centres in.
struct Client {
  model::ModelPublisher models;
  bus::Writer<wire::MarkerSet> sets;
  bus::Writer<wire::MarkerFrame> frames;
  bus::Reader<wire::RegionPoses> poses;
  bus::Reader<wire::JointCentres> joints;
  std::map<uint64_t, wire::RegionPoses> got_poses;
  std::map<uint64_t, wire::JointCentres> got_joints;
  explicit Client(bus::Participant& p)
      : models(p),
        sets(p, fusion::topics::marker_set, bus::QosProfile::model),
        frames(p, fusion::topics::markers, bus::QosProfile::stream, 1024),
        poses(p, fusion::topics::regions, bus::QosProfile::stream, 1024),
        joints(p, fusion::topics::joints, bus::QosProfile::stream, 1024) {}
  void drain() {
    while (auto s = poses.try_take()) got_poses[s->data.header.frame_index] = s->data;
    while (auto s = joints.try_take()) got_joints[s->data.header.frame_index] = s->data;
  }
};

// Spins the node until the client holds `n` pose samples.
bool spin_until(fusion::FusionNode& node, Client& c, size_t n) {
  return wait_until(
      [&] {
        node.spin_once(std::chrono::milliseconds(5));
        c.drain();
        return c.got_poses.size() >= n && c.got_joints.size() >= n;
      },
      kWait);
}

const float kFloat = 1e-6f;  // the wire carries marker positions as float

TEST_P(FusionNodeOnBus, FusesEveryFrameOntoTheModel) {
  const auto m = model::make_phantom_model();
  const auto trial = model::make_phantom_trial(m, {.frames = 120});
  Client client(writer_side());
  fusion::FusionNode node(reader_side(), {});
  ASSERT_TRUE(client.frames.wait_for_matched(1, kWait));
  ASSERT_TRUE(node.wait_for_sources(1, kWait));
  // Frames first: the node keeps them until the model and the marker set arrive.
  for (size_t f = 0; f < 20; ++f) client.frames.write(marker_frame(trial, f));
  ASSERT_TRUE(
      wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)), node.counters().frames_in >= 20; }, kWait));
  EXPECT_EQ(node.counters().frames_out, 0u);
  client.models.publish(m);
  client.sets.write(marker_set(trial));
  for (size_t f = 20; f < trial.positions.size(); ++f) client.frames.write(marker_frame(trial, f));
  ASSERT_TRUE(spin_until(node, client, trial.positions.size())) << node.last_error();

  double worst = 0;
  for (const auto& [f, sample] : client.got_poses) {
    ASSERT_EQ(sample.poses.size(), 2u);
    EXPECT_EQ(sample.header.model_revision, m.revision);
    for (size_t r = 0; r < 2; ++r) {
      EXPECT_EQ(sample.poses[r].quality, wire::PoseQuality::POSE_GOOD) << "frame " << f;
      const Eigen::Vector3d at = m.regions[r].landmarks[0].position;
      worst = std::max(worst, (pose_of(sample.poses[r].transform) * at - trial.region_motion[f][r] * at).norm());
    }
    const auto& j = client.got_joints.at(f).joints;
    ASSERT_EQ(j.size(), 1u);
    ASSERT_EQ(j[0].coordinates.size(), 3u);
    for (size_t k = 0; k < 3; ++k) EXPECT_NEAR(j[0].coordinates[k], trial.hip_coordinates[f][k], 1e-5) << "frame " << f;
    EXPECT_GT(j[0].confidence, 0.99);
  }
  // Float marker positions over ~1 m: a few micrometres.
  EXPECT_LT(worst, 1e-5);
  EXPECT_EQ(node.counters().frames_out, trial.positions.size());
  EXPECT_EQ(node.counters().bad_samples, 0u);
  (void)kFloat;
}

TEST_P(FusionNodeOnBus, SwitchesRevisionMidStreamAndSurvivesARestart) {
  const auto m1 = model::make_phantom_model();
  const auto trial = model::make_phantom_trial(m1, {.frames = 60});
  Client client(writer_side());
  client.models.publish(m1);
  client.sets.write(marker_set(trial));
  {
    // The service's process: a participant of its own, gone with it.
    bus::Participant process(test_options(GetParam().reader, partition()));
    fusion::FusionNode node(process, {});
    ASSERT_TRUE(client.frames.wait_for_matched(1, kWait));
    ASSERT_TRUE(node.wait_for_sources(1, kWait));
    ASSERT_TRUE(
        wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)), node.engine() != nullptr; }, kWait));
    for (size_t f = 0; f < 30; ++f) client.frames.write(marker_frame(trial, f));
    ASSERT_TRUE(spin_until(node, client, 30));
    auto m2 = m1;
    m2.revision = 2;
    client.models.publish(m2);
    ASSERT_TRUE(wait_until(
        [&] { return node.spin_once(std::chrono::milliseconds(5)), node.counters().model_revision == 2; }, kWait));
    for (size_t f = 30; f < 45; ++f) client.frames.write(marker_frame(trial, f));
    ASSERT_TRUE(spin_until(node, client, 45));
    for (size_t f = 30; f < 45; ++f) EXPECT_EQ(client.got_poses.at(f).header.model_revision, 2u) << "frame " << f;
  }
  // A new node (the service restarted) gets the model and marker set from transient-local data.
  // Readers take its poses once they have seen the old process go (exclusive ownership: a
  // Fast DDS reader notices a Cyclone participant's end by its lease only).
  ASSERT_TRUE(wait_until([&] { return client.poses.matched() == 0; }, kWait));
  fusion::FusionNode restarted(reader_side(), {});
  ASSERT_TRUE(client.frames.wait_for_matched(1, kWait));
  ASSERT_TRUE(restarted.wait_for_sources(1, kWait));
  ASSERT_TRUE(wait_until(
      [&] { return restarted.spin_once(std::chrono::milliseconds(5)), restarted.engine() != nullptr; }, kWait));
  EXPECT_EQ(restarted.counters().model_revision, 2u);
  for (size_t f = 45; f < 60; ++f) client.frames.write(marker_frame(trial, f));
  ASSERT_TRUE(spin_until(restarted, client, 60));
}

TEST_P(FusionNodeOnBus, BadSamplesAreReportedAndTheStreamKeepsFlowing) {
  const auto m = model::make_phantom_model();
  const auto trial = model::make_phantom_trial(m, {.frames = 10});
  Client client(writer_side());
  bus::Reader<wire::ServiceStatus> status(writer_side(), fusion::topics::status, bus::QosProfile::status);
  fusion::FusionNode node(reader_side(), {});
  client.models.publish(m);
  client.sets.write(marker_set(trial));
  ASSERT_TRUE(client.frames.wait_for_matched(1, kWait));
  ASSERT_TRUE(node.wait_for_sources(1, kWait));
  ASSERT_TRUE(
      wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)), node.engine() != nullptr; }, kWait));
  for (size_t f = 0; f < 10; ++f) {
    auto s = marker_frame(trial, f);
    if (f == 3) s.positions.pop_back();                                    // inconsistent arrays
    if (f == 5) s.positions[0] = std::numeric_limits<float>::quiet_NaN();  // NaN in a valid slot
    client.frames.write(s);
  }
  ASSERT_TRUE(spin_until(node, client, 9)) << node.last_error();
  EXPECT_EQ(client.got_poses.count(3), 0u);
  ASSERT_EQ(client.got_poses.count(5), 1u);
  for (const auto& p : client.got_poses.at(5).poses) {
    EXPECT_TRUE(std::isfinite(p.transform.t[0]));
    EXPECT_NE(p.quality, wire::PoseQuality::POSE_UNSOLVED);
  }
  EXPECT_EQ(node.counters().bad_samples, 2u);
  EXPECT_NE(node.last_error().find("sample 5"), std::string::npos) << node.last_error();
  std::optional<wire::ServiceStatus> degraded;
  wait_until(
      [&] {
        while (auto s = status.try_take())
          if (s->data.service == "fusion" && s->data.state == wire::ServiceState::SERVICE_DEGRADED) degraded = s->data;
        return degraded.has_value();
      },
      kWait);
  ASSERT_TRUE(degraded.has_value());
}

TEST_P(FusionNodeOnBus, RetargetingIsSwitchedOnThroughTheControlTopic) {
  const auto m = model::make_phantom_model();
  const auto trial = model::make_phantom_trial(m, {.frames = 40});
  Client client(writer_side());
  bus::Writer<wire::RetargetingRequest> requests(writer_side(), fusion::topics::retargeting, bus::QosProfile::stream);
  fusion::FusionNode node(reader_side(), {});
  client.models.publish(m);
  client.sets.write(marker_set(trial));
  ASSERT_TRUE(requests.wait_for_matched(1, kWait));
  ASSERT_TRUE(client.frames.wait_for_matched(1, kWait));
  ASSERT_TRUE(node.wait_for_sources(1, kWait));
  ASSERT_TRUE(
      wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)), node.engine() != nullptr; }, kWait));
  EXPECT_EQ(node.engine()->skeleton(), nullptr);
  requests.write(
      {.subject = "phantom", .request_id = 1, .enabled = true, .step_length_scale = 1, .keep_foot_contacts = true});
  ASSERT_TRUE(wait_until(
      [&] { return node.spin_once(std::chrono::milliseconds(5)), node.engine() && node.engine()->skeleton(); }, kWait));
  // The femur is 10 % shorter in the target skeleton (pelvis -> hip -> femur end).
  auto lengths = node.engine()->skeleton()->rest_lengths();
  ASSERT_EQ(lengths.size(), 3u);
  lengths.back() *= 0.9;
  requests.write({.subject = "phantom",
                  .request_id = 2,
                  .enabled = true,
                  .step_length_scale = 1,
                  .keep_foot_contacts = true,
                  .segment_lengths = lengths});
  // An invalid request is refused with its id, and the last good constraints stay.
  requests.write(
      {.subject = "phantom", .request_id = 3, .enabled = true, .step_length_scale = -1, .keep_foot_contacts = true});
  ASSERT_TRUE(
      wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)), node.counters().bad_samples > 0; }, kWait));
  EXPECT_NE(node.last_error().find("request 3"), std::string::npos) << node.last_error();
  std::vector<fusion::FusionFrame> frames;
  node.on_frame([&](const fusion::FusionFrame& f, const fusion::FusionEngine&) { frames.push_back(f); });
  for (size_t f = 0; f < 40; ++f) client.frames.write(marker_frame(trial, f));
  ASSERT_TRUE(spin_until(node, client, 40)) << node.last_error();
  ASSERT_EQ(frames.size(), 40u);
  for (const auto& f : frames) {
    EXPECT_TRUE(f.retargeted);
    EXPECT_LT(f.retarget_length_error_m, 1e-3) << "frame " << f.frame_index;
    // The regions stay joined at the hip: both place the joint centre at the same point.
    EXPECT_GT(f.joints[0].confidence, 0.99);
  }
  EXPECT_EQ(node.counters().bad_samples, 1u) << node.last_error();
}

// Retargeting asked for on a model it cannot use (here: an end landmark the femur lacks): a
// named error on status, and every frame is fused and published without retargeting.
TEST_P(FusionNodeOnBus, RetargetingAModelCannotUseIsANamedErrorAndTheFramesFlow) {
  const auto m = model::make_phantom_model();
  const auto trial = model::make_phantom_trial(m, {.frames = 30});
  Client client(writer_side());
  fusion::FusionNodeOptions options;
  options.fusion.retarget = true;
  options.fusion.skeleton.end_landmarks["femur_r"] = {"no_such_landmark"};
  fusion::FusionNode node(reader_side(), options);
  ASSERT_TRUE(client.frames.wait_for_matched(1, kWait));
  ASSERT_TRUE(node.wait_for_sources(1, kWait));
  client.models.publish(m);
  client.sets.write(marker_set(trial));
  for (size_t f = 0; f < 30; ++f) client.frames.write(marker_frame(trial, f));
  ASSERT_TRUE(spin_until(node, client, 30)) << node.last_error();
  EXPECT_EQ(node.counters().frames_out, 30u);
  ASSERT_NE(node.engine(), nullptr);
  EXPECT_EQ(node.engine()->skeleton(), nullptr);
  const auto status = node.status().last();
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->state, runtime::State::degraded);
  EXPECT_NE(status->message.find("retargeting is off: skeleton: end landmark no_such_landmark is not on femur_r"),
            std::string::npos)
      << status->message;
  for (const auto& [f, sample] : client.got_poses)
    for (const auto& p : sample.poses) EXPECT_EQ(p.quality, wire::PoseQuality::POSE_GOOD) << "frame " << f;
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, FusionNodeOnBus, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
