// The scaling service's bus node in-process, across vendors: the node (on the writer-side
// participant) scales the phantom to the phantom patient and publishes the model; a client
// (on the reader-side participant) assembles it, sends landmarks and rescale requests, and
// watches status/services. Bad samples are reported, and the node keeps working.
#include <harness/bus_fixture.hpp>

#include <model_bus/model_bus.hpp>
#include <model/phantom.hpp>
#include <scaling_node/scaling_node.hpp>
#include <scaling/phantom_patient.hpp>
#include <scaling/scaling.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>

namespace {

using namespace msk::testing;
using namespace msk;

using ScalingNodeOnBus = BusPairTest;

const model::PatientModel& atlas() {
  static const model::PatientModel m = model::make_phantom_model();
  return m;
}

scaling::PatientLandmarks patient() {
  return scaling::phantom_patient_landmarks(atlas(), scaling::phantom_patient_truth(atlas()));
}

wire::LandmarkSet patient_set() {
  wire::LandmarkSet set{.subject = "phantom", .set_name = "patient"};
  for (const auto& l : patient().landmarks)
    set.landmarks.push_back({.name = l.name, .position = {l.position.x(), l.position.y(), l.position.z()}});
  return set;
}

scaling::ScalingOptions fast_options() { return {.method = scaling::Method::marker_pair}; }

std::string first_missing(const model::ModelAssembler& a) {
  const auto m = a.missing();
  return m.empty() ? std::string("(nothing)") : m.front();
}

// Waits for a complete model of `revision` (older revisions still in flight are skipped).
std::optional<model::PatientModel> wait_for_revision(model::ModelAssembler& assembler, uint32_t revision) {
  std::optional<model::PatientModel> got;
  wait_until(
      [&] {
        if (auto m = assembler.poll()) got = std::move(m);
        return got && got->revision >= revision;
      },
      kWait);
  return got;
}

// Polls the node until it has rescaled (poll() > 0) or the wait passes; the rescales done.
int poll_until_rescaled(scaling::ScalingNode& node) {
  int done = 0;
  wait_until(
      [&] {
        done += node.poll();
        return done > 0;
      },
      kWait);
  return done;
}

// Polls the node until last_error() changes from `before`; every poll must rescale nothing.
bool poll_until_error(scaling::ScalingNode& node, const std::string& before) {
  return wait_until(
      [&] {
        EXPECT_EQ(node.poll(), 0);
        return node.last_error() != before;
      },
      kWait);
}

// Takes status samples until a degraded one of the scaling service arrives.
std::optional<wire::ServiceStatus> wait_for_degraded(bus::Reader<wire::ServiceStatus>& status) {
  std::optional<wire::ServiceStatus> got;
  wait_until(
      [&] {
        while (auto s = status.try_take())
          if (s->data.service == "scaling" && s->data.state == wire::ServiceState::SERVICE_DEGRADED) got = s->data;
        return got.has_value();
      },
      kWait);
  return got;
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

TEST_P(ScalingNodeOnBus, RescalePublishesTheScaledModel) {
  scaling::ScalingNode node(writer_side(), atlas(), fast_options());
  model::ModelAssembler assembler(reader_side(), "phantom");
  ASSERT_TRUE(node.wait_for_subscribers(1, kWait));
  const auto& result = node.rescale(patient(), scaling::Method::marker_pair);
  EXPECT_EQ(result.model.revision, atlas().revision + 1);

  auto model = wait_for_revision(assembler, atlas().revision + 1);
  ASSERT_TRUE(model.has_value()) << "missing: " << first_missing(assembler);
  EXPECT_EQ(model->subject, "phantom");
  EXPECT_EQ(model->revision, atlas().revision + 1);
  EXPECT_TRUE(assembler.missing().empty());
  EXPECT_TRUE(assembler.rejected().empty());

  // The femur is 15 % longer: its landmarks moved (in the atlas frame).
  const auto* femur = model->find_region("femur_r");
  const auto* atlas_femur = atlas().find_region("femur_r");
  ASSERT_NE(femur, nullptr);
  ASSERT_NE(atlas_femur, nullptr);
  ASSERT_EQ(femur->landmarks.size(), atlas_femur->landmarks.size());
  double moved = 0;
  for (size_t i = 0; i < femur->landmarks.size(); ++i) {
    EXPECT_EQ(femur->landmarks[i].name, atlas_femur->landmarks[i].name);
    EXPECT_TRUE(femur->landmarks[i].position.allFinite()) << femur->landmarks[i].name;
    moved = std::max(moved, (femur->landmarks[i].position - atlas_femur->landmarks[i].position).norm());
  }
  EXPECT_GT(moved, 0.01) << "femur landmarks did not move";

  // Same meshes, same vertex counts.
  ASSERT_EQ(model->meshes.size(), atlas().meshes.size());
  for (size_t i = 0; i < atlas().meshes.size(); ++i) {
    EXPECT_EQ(model->meshes[i].name, atlas().meshes[i].name);
    EXPECT_EQ(model->meshes[i].mesh.vertices.rows(), atlas().meshes[i].mesh.vertices.rows()) << atlas().meshes[i].name;
  }
}

TEST_P(ScalingNodeOnBus, RequestRescalesWithItsMethod) {
  scaling::ScalingNode node(writer_side(), atlas(), fast_options());
  model::ModelAssembler assembler(reader_side(), "phantom");
  bus::Writer<wire::ScalingRequest> requests(reader_side(), scaling::topics::request, bus::QosProfile::stream);
  node.rescale(patient(), scaling::Method::marker_pair);
  ASSERT_TRUE(wait_for_revision(assembler, atlas().revision + 1).has_value())
      << "missing: " << first_missing(assembler);

  // Volatile topic: the request must not be written before the node's reader is matched.
  ASSERT_TRUE(requests.wait_for_matched(1, kWait));
  requests.write({.subject = "phantom", .request_id = 7, .method = "tps"});
  ASSERT_EQ(poll_until_rescaled(node), 1) << "last error: " << node.last_error();
  ASSERT_TRUE(node.last().has_value());
  EXPECT_EQ(node.last()->report.method, scaling::Method::thin_plate_spline);
  EXPECT_EQ(node.last()->model.revision, atlas().revision + 2);
  EXPECT_TRUE(node.last_error().empty()) << node.last_error();

  auto model = wait_for_revision(assembler, atlas().revision + 2);
  ASSERT_TRUE(model.has_value()) << "missing: " << first_missing(assembler);
  EXPECT_EQ(model->revision, atlas().revision + 2);
  EXPECT_TRUE(assembler.rejected().empty());
}

TEST_P(ScalingNodeOnBus, BadSamplesAreReportedAndTheNodeKeepsWorking) {
  scaling::ScalingNode node(writer_side(), atlas(), fast_options());
  model::ModelAssembler assembler(reader_side(), "phantom");
  bus::Writer<wire::LandmarkSet> landmarks(reader_side(), scaling::topics::landmarks, bus::QosProfile::model);
  bus::Writer<wire::ScalingRequest> requests(reader_side(), scaling::topics::request, bus::QosProfile::stream);
  bus::Reader<wire::ServiceStatus> status(reader_side(), scaling::topics::status, bus::QosProfile::status);
  // Status is best-effort and volatile: be matched before anything is reported.
  ASSERT_TRUE(status.wait_for_matched(1, kWait));
  ASSERT_TRUE(landmarks.wait_for_matched(1, kWait));
  ASSERT_TRUE(requests.wait_for_matched(1, kWait));

  // A landmark set with a NaN coordinate: no rescale, an error naming topic and sample.
  wire::LandmarkSet nan_set = patient_set();
  ASSERT_GT(nan_set.landmarks.size(), 2u);
  nan_set.landmarks[2].position.y = std::numeric_limits<double>::quiet_NaN();
  const std::string nan_name = nan_set.landmarks[2].name;
  landmarks.write(nan_set);
  ASSERT_TRUE(poll_until_error(node, ""));
  expect_contains(node.last_error(), scaling::topics::landmarks);
  expect_contains(node.last_error(), "'patient'");
  expect_contains(node.last_error(), "'phantom'");
  expect_contains(node.last_error(), "'" + nan_name + "'");
  EXPECT_FALSE(node.last().has_value());
  auto degraded = wait_for_degraded(status);
  ASSERT_TRUE(degraded.has_value());
  EXPECT_EQ(degraded->bad_samples, 1u);
  EXPECT_EQ(degraded->message, node.last_error());
  EXPECT_EQ(degraded->model_revision, atlas().revision);

  // A good set still rescales.
  landmarks.write(patient_set());
  ASSERT_EQ(poll_until_rescaled(node), 1) << "last error: " << node.last_error();
  auto model = wait_for_revision(assembler, atlas().revision + 1);
  ASSERT_TRUE(model.has_value()) << "missing: " << first_missing(assembler);
  EXPECT_EQ(model->revision, atlas().revision + 1);

  // A request with an unknown method: no rescale, an error naming the request and method.
  const std::string before = node.last_error();
  requests.write({.subject = "phantom", .request_id = 8, .method = "no-such-method"});
  ASSERT_TRUE(poll_until_error(node, before));
  expect_contains(node.last_error(), std::string(scaling::topics::request) + " 8");
  expect_contains(node.last_error(), "no-such-method");
  EXPECT_EQ(node.last()->model.revision, atlas().revision + 1);
  degraded = wait_for_degraded(status);
  ASSERT_TRUE(degraded.has_value());
  EXPECT_EQ(degraded->bad_samples, 2u);
  EXPECT_EQ(degraded->message, node.last_error());

  // And afterwards a good set rescales again: the revision goes on increasing.
  landmarks.write(patient_set());
  ASSERT_EQ(poll_until_rescaled(node), 1) << "last error: " << node.last_error();
  EXPECT_EQ(node.last()->model.revision, atlas().revision + 2);
  model = wait_for_revision(assembler, atlas().revision + 2);
  ASSERT_TRUE(model.has_value()) << "missing: " << first_missing(assembler);
  EXPECT_EQ(model->revision, atlas().revision + 2);
  EXPECT_TRUE(assembler.rejected().empty());
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, ScalingNodeOnBus, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
