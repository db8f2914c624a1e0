// The fibres service's bus node in-process, across vendors: a client publishes the phantom
// model and, per frame, each muscle's deformed surface (embedded mode, as the wrapping service
// would) or the region poses (kinematic mode); the node publishes one fibre set per muscle per
// frame. The rest frame reproduces the decomposition, a rigid motion of everything moves the
// fibres rigidly, headers are carried through, and bad samples are named while the other
// muscles and the next frames flow. In the lossless stream mode every frame of a burst is
// evaluated, none superseded.
//
// The phantom's vertices are put on a 2^-20 m grid, so the surfaces (float on the wire) and
// the rigid motion used (a quarter turn about z and a dyadic shift) are exact in float: the
// fibres' rigidity is measured free of the wire's rounding of the input.
#include <harness/bus_fixture.hpp>

#include <fibres/decomposition.hpp>
#include <io/vtp.hpp>
#include <model_bus/model_bus.hpp>
#include <model/muscle_share.hpp>
#include <model/phantom.hpp>
#include <fibres_node/fibres_node.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <numbers>

namespace {

using namespace msk::testing;
using namespace msk;

using FibresNodeOnBus = BusPairTest;
using Key = std::pair<std::string, uint64_t>;  // muscle, frame

model::PatientModel gridded_phantom() {
  auto m = model::make_phantom_model();
  for (auto& part : m.meshes) part.mesh.vertices = (part.mesh.vertices * 0x1p20).array().round() * 0x1p-20;
  return m;
}

/// A quarter turn about z and a shift by (0.25, -0.5, 0.125) m.
model::Pose rigid_motion() {
  return {Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ())), {0.25, -0.5, 0.125}};
}

wire::FrameHeader header_of(uint64_t frame, uint32_t revision) {
  return {.frame_index = frame, .source_stamp_ns = 1'000'000 + static_cast<int64_t>(frame), .model_revision = revision};
}

/// The muscle's surface moved by `motion`, as muscle/mesh carries it.
wire::DeformedMesh mesh_sample(const model::PatientModel& m, const model::Muscle& muscle, const wire::FrameHeader& h,
                               const model::Pose& motion) {
  wire::DeformedMesh out{.subject = m.subject, .muscle = muscle.name, .header = h};
  const auto& v = m.find_mesh(muscle.mesh_part)->mesh.vertices;
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const Eigen::Vector3d p = motion * Eigen::Vector3d(v.row(i).transpose());
    for (int k = 0; k < 3; ++k) out.vertices.push_back(static_cast<float>(p[k]));
  }
  return out;
}

/// Every region moved by `motion`.
wire::RegionPoses poses_sample(const model::PatientModel& m, const wire::FrameHeader& h, const model::Pose& motion) {
  wire::RegionPoses out{.subject = m.subject, .header = h};
  const auto& q = motion.rotation;
  const auto& t = motion.translation;
  for (const auto& r : m.regions)
    out.poses.push_back(
        {.region = r.name, .transform = {.q = {q.w(), q.x(), q.y(), q.z()}, .t = {t.x(), t.y(), t.z()}}});
  return out;
}

/// A folder removed with everything in it when the test ends.
struct TempDir {
  std::filesystem::path path;
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

/// The test's side of the bus: the model and the inputs out, the fibre sets in.
struct Client {
  model::ModelPublisher models;
  bus::Writer<wire::DeformedMesh> meshes;
  bus::Writer<wire::RegionPoses> poses;
  bus::Reader<wire::FibreSet> fibres;
  std::map<Key, wire::FibreSet> got;
  size_t received = 0;
  explicit Client(bus::Participant& p)
      : models(p),
        meshes(p, fibres::topics::meshes, bus::QosProfile::stream, 64),
        poses(p, fibres::topics::regions, bus::QosProfile::stream, 64),
        fibres(p, fibres::topics::fibres, bus::QosProfile::stream, 256) {}
  void drain() {
    while (auto s = fibres.try_take()) got[{s->data.muscle, s->data.header.frame_index}] = s->data, ++received;
  }
};

/// The node under test with its client, the model published, every muscle decomposed, and
/// the double-precision lengths of every finished frame kept.
struct Rig {
  const model::PatientModel model = gridded_phantom();
  Client client;
  fibres::FibresNode node;
  std::mutex mutex;
  std::map<Key, std::vector<double>> lengths;

  Rig(bus::Participant& writer, bus::Participant& reader, fibres::FibresNodeOptions options)
      : client(writer), node(reader, std::move(options)) {
    node.on_fibres([this](const fibres::FibreResult& r) {
      std::lock_guard lock(mutex);
      if (r.frame) lengths[{r.muscle, r.header.frame_index}] = r.frame->lengths;
    });
  }
  /// Publishes the model and waits until the node follows it with every muscle decomposed.
  ::testing::AssertionResult start() {
    client.models.publish(model);
    if (!node.wait_for_sources(1, kWait)) return ::testing::AssertionFailure() << "no input writer matched";
    if (!client.fibres.wait_for_matched(1, kWait)) return ::testing::AssertionFailure() << "no fibre writer matched";
    if (!wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)), node.has_model(); }, kWait))
      return ::testing::AssertionFailure() << "no model";
    if (!node.wait_idle(kWait)) return ::testing::AssertionFailure() << "not decomposed";
    return ::testing::AssertionSuccess();
  }
  /// Spins until the node has taken `inputs` samples in all and finished them.
  ::testing::AssertionResult settle(uint64_t inputs) {
    if (!wait_until([&] { return node.spin_once(std::chrono::milliseconds(5)), node.counters().frames_in >= inputs; },
                    kWait))
      return ::testing::AssertionFailure() << node.counters().frames_in << " of " << inputs << " samples taken";
    return node.wait_idle(kWait) ? ::testing::AssertionSuccess() : ::testing::AssertionFailure() << "not idle";
  }
  /// Waits until the client holds `n` fibre sets.
  bool receive(size_t n) {
    return wait_until([&] { return client.drain(), client.got.size() >= n; }, kWait);
  }
  /// One frame moved by `motion` in the node's mode: every muscle's surface, or every region.
  void send(fibres::FibreMode mode, uint64_t frame, const model::Pose& motion) {
    const auto h = header_of(frame, model.revision);
    if (mode == fibres::FibreMode::kinematic) return client.poses.write(poses_sample(model, h, motion));
    for (const auto& mu : model.muscles) client.meshes.write(mesh_sample(model, mu, h, motion));
  }
};

/// The rest fibres of `muscle` as the node's options decompose it (independently of the node).
fibres::FibreFrame reference(const model::PatientModel& m, const model::Muscle& muscle,
                             const fibres::FibresNodeOptions& options) {
  const auto set = fibres::decompose(m.find_mesh(muscle.mesh_part)->mesh, muscle.origin_area, muscle.insertion_area,
                                     fibres::decomposition_options(muscle, options));
  return fibres::rest_frame(set);
}

/// Largest distance between the sample's points and `motion` applied to the rest fibres.
double worst_offset(const wire::FibreSet& s, const fibres::FibreFrame& rest, const model::Pose& motion) {
  double worst = 0;
  for (Eigen::Index c = 0; c < rest.points.cols(); ++c) {
    const Eigen::Vector3d p(s.points[size_t(3 * c)], s.points[size_t(3 * c + 1)], s.points[size_t(3 * c + 2)]);
    worst = std::max(worst, (p - motion * Eigen::Vector3d(rest.points.col(c))).norm());
  }
  return worst;
}

/// Frame 0 at rest, frame 1 rigidly moved, in `mode`: one fibre set per muscle per frame with
/// the decomposition's counts, the rest fibres reproduced, the moved ones moved rigidly.
void check_rest_and_rigid(bus::Participant& writer, bus::Participant& reader, fibres::FibreMode mode) {
  const fibres::FibresNodeOptions options{.mode = mode};
  Rig rig(writer, reader, options);
  ASSERT_TRUE(rig.start());
  const model::Pose motions[] = {model::Pose{}, rigid_motion()};
  const uint64_t per_frame = mode == fibres::FibreMode::kinematic ? 1 : rig.model.muscles.size();
  for (uint64_t f = 0; f < 2; ++f) {
    rig.send(mode, f, motions[f]);
    ASSERT_TRUE(rig.settle(per_frame * (f + 1)));
  }
  const size_t expected = 2 * rig.model.muscles.size();
  ASSERT_TRUE(rig.receive(expected)) << rig.client.got.size() << " fibre sets; " << rig.node.last_error();
  EXPECT_EQ(rig.client.received, expected);
  for (const auto& mu : rig.model.muscles) {
    const auto rest = reference(*rig.node.model(), mu, options);
    const auto n = static_cast<size_t>(rest.fibres);
    for (uint64_t f = 0; f < 2; ++f) {
      const auto& s = rig.client.got.at({mu.name, f});
      EXPECT_EQ(s.subject, rig.model.subject);
      EXPECT_EQ(s.header, header_of(f, rig.model.revision)) << mu.name;
      ASSERT_EQ(s.fibre_count, n) << mu.name;
      ASSERT_EQ(s.segment_count, static_cast<uint32_t>(rest.segments)) << mu.name;
      ASSERT_EQ(s.points.size(), 3 * n * (rest.segments + 1u)) << mu.name;
      ASSERT_EQ(s.lengths.size(), n);
      ASSERT_EQ(s.rest_lengths.size(), n);
      EXPECT_LT(worst_offset(s, rest, motions[f]), 1e-6) << mu.name << " frame " << f;
      const auto& exact = rig.lengths.at({mu.name, f});
      for (size_t i = 0; i < n; ++i) {
        // 1e-7: the embedded binding applies its mean value weights in single precision.
        EXPECT_NEAR(exact[i] / rest.lengths[i], 1.0, 1e-7) << mu.name << " frame " << f << " fibre " << i;
        EXPECT_NEAR(s.lengths[i] / rest.lengths[i], 1.0, 1e-6) << mu.name << " frame " << f << " fibre " << i;
        EXPECT_NEAR(s.rest_lengths[i] / rest.lengths[i], 1.0, 1e-6) << mu.name << " fibre " << i;
      }
    }
  }
  const auto c = rig.node.counters();
  EXPECT_EQ(c.decompositions, rig.model.muscles.size());
  EXPECT_EQ(c.muscle_errors + c.bad_samples + c.dropped, 0u) << rig.node.last_error();
}

TEST_P(FibresNodeOnBus, EmbeddedFibresAtRestAndUnderARigidMotion) {
  check_rest_and_rigid(writer_side(), reader_side(), fibres::FibreMode::embedded);
}

TEST_P(FibresNodeOnBus, KinematicFibresAtRestAndUnderARigidMotion) {
  check_rest_and_rigid(writer_side(), reader_side(), fibres::FibreMode::kinematic);
}

// A burst of frames, all at once, in kinematic mode: live, each muscle's worker keeps only the
// newest (drops counted); lossless (both participants in the lossless stream mode), every
// frame of every muscle is evaluated and published in order, none dropped.
TEST_P(FibresNodeOnBus, LosslessEvaluatesEveryFrameOfABurst) {
  const int frames = 60;  // within the live readers' depth (64): the bus keeps them all
  for (const auto mode : {bus::StreamMode::live, bus::StreamMode::lossless}) {
    const auto partition = unique_partition();
    bus::Participant writer(test_options(GetParam().writer, partition, mode)),
        reader(test_options(GetParam().reader, partition, mode));
    Rig rig(writer, reader, {.mode = fibres::FibreMode::kinematic});
    ASSERT_TRUE(rig.start());
    for (int f = 0; f < frames; ++f) rig.send(fibres::FibreMode::kinematic, static_cast<uint64_t>(f), rigid_motion());
    ASSERT_TRUE(rig.settle(frames));
    const size_t expected = rig.model.muscles.size() * frames;
    const auto c = rig.node.counters();
    if (mode == bus::StreamMode::live) {
      EXPECT_GT(c.dropped, 0u) << "a burst the workers kept up with shows nothing";
      continue;
    }
    ASSERT_TRUE(rig.receive(expected)) << rig.client.got.size() << " of " << expected << "; " << rig.node.last_error();
    EXPECT_EQ(rig.client.received, expected);
    EXPECT_EQ(c.dropped, 0u);
    EXPECT_EQ(c.fibre_sets_out, expected);
  }
}

// Frames 0-3 each spoil the first muscle's surface: too few vertices, a NaN vertex, a muscle
// the model does not have, another model revision; frame 4 is good throughout. Each bad
// sample is named, the other muscles' fibres of the same frame flow, and so does frame 4.
// The fibre and segment counts come from the options (0 would take the model's); the VTP
// series holds the frames published.
TEST_P(FibresNodeOnBus, BadSamplesAreNamedAndTheOthersFlow) {
  const TempDir vtp{std::filesystem::temp_directory_path() / ("msk_fibres_" + partition())};
  Rig rig(writer_side(), reader_side(), {.fibres = 8, .segments = 5, .vtp_dir = vtp.path});
  ASSERT_TRUE(rig.start());
  const auto& m = rig.model;
  const auto& bad = m.muscles.front();
  struct Case {
    std::function<void(wire::DeformedMesh&)> spoil;
    std::string expect;
  };
  const std::vector<Case> cases{
      {[](wire::DeformedMesh& s) { s.vertices.resize(s.vertices.size() - 3); }, "coordinates"},
      {[](wire::DeformedMesh& s) { s.vertices[7] = std::nanf(""); }, "vertex 2 is not finite"},
      {[](wire::DeformedMesh& s) { s.muscle = "soleus_r"; }, "soleus_r is not in model"},
      {[](wire::DeformedMesh& s) { s.header.model_revision += 1; }, "revision"}};
  uint64_t inputs = 0;
  for (uint64_t f = 0; f < cases.size(); ++f) {
    for (const auto& mu : m.muscles) {
      auto s = mesh_sample(m, mu, header_of(f, m.revision), {});
      if (&mu == &bad) cases[f].spoil(s);
      rig.client.meshes.write(s);
    }
    inputs += m.muscles.size();
    ASSERT_TRUE(rig.settle(inputs));
    EXPECT_EQ(rig.node.counters().bad_samples, f + 1);
    EXPECT_NE(rig.node.last_error().find(cases[f].expect), std::string::npos) << rig.node.last_error();
    EXPECT_NE(rig.node.last_error().find("frame " + std::to_string(f)), std::string::npos) << rig.node.last_error();
  }
  rig.send(fibres::FibreMode::embedded, cases.size(), {});
  ASSERT_TRUE(rig.settle(inputs + m.muscles.size()));
  const size_t expected = cases.size() * (m.muscles.size() - 1) + m.muscles.size();
  ASSERT_TRUE(rig.receive(expected)) << rig.client.got.size() << " fibre sets; " << rig.node.last_error();
  for (const auto& mu : m.muscles)
    for (uint64_t f = 0; f <= cases.size(); ++f) {
      const bool published = rig.client.got.count({mu.name, f}) == 1;
      EXPECT_EQ(published, &mu != &bad || f == cases.size()) << mu.name << " frame " << f;
      if (published) {
        EXPECT_EQ(rig.client.got.at({mu.name, f}).fibre_count, 8u);
        EXPECT_EQ(rig.client.got.at({mu.name, f}).segment_count, 5u);
      }
    }
  EXPECT_EQ(rig.node.counters().muscle_errors, 0u) << rig.node.last_error();
  ASSERT_EQ(rig.node.finish_series().size(), m.muscles.size());
  for (const auto& mu : m.muscles) {
    EXPECT_EQ(io::read_pvd(vtp.path / (mu.name + ".pvd")).size(), &mu == &bad ? 1u : cases.size() + 1) << mu.name;
  }
}

// Two shards in the embedded mode: each decomposes only its own muscles, takes the others'
// surfaces as another shard's (no error), and together they publish every muscle's fibres of
// every frame exactly once.
TEST_P(FibresNodeOnBus, TwoShardsTogetherPublishEveryMuscleOnce) {
  const auto m = gridded_phantom();
  ASSERT_GE(m.muscles.size(), 2u);
  Client client(writer_side());
  fibres::FibresNode first(reader_side(), {.share = model::MuscleShare::shard(1, 2)});
  fibres::FibresNode second(reader_side(), {.share = model::MuscleShare::shard(2, 2)});
  client.models.publish(m);
  ASSERT_TRUE(first.wait_for_sources(1, kWait) && second.wait_for_sources(1, kWait));
  ASSERT_TRUE(client.fibres.wait_for_matched(2, kWait));
  auto spin = [&] { first.spin_once(std::chrono::milliseconds(2)), second.spin_once(std::chrono::milliseconds(2)); };
  ASSERT_TRUE(wait_until([&] { return spin(), first.has_model() && second.has_model(); }, kWait));
  ASSERT_TRUE(first.wait_idle(kWait) && second.wait_idle(kWait));
  std::vector<std::string> names;
  for (const auto& mu : m.muscles) names.push_back(mu.name);
  for (const auto& mu : m.muscles) {
    const bool in_first = model::shard_of(mu.name, names, 2) == 1;
    EXPECT_EQ(first.decomposition(mu.name) != nullptr, in_first) << mu.name;
    EXPECT_EQ(second.decomposition(mu.name) != nullptr, !in_first) << mu.name;
  }
  const uint64_t frames = 3;
  // A frame at a time, each finished before the next: a worker keeps only the newest frame.
  for (uint64_t f = 0; f < frames; ++f) {
    for (const auto& mu : m.muscles) client.meshes.write(mesh_sample(m, mu, header_of(f, m.revision), rigid_motion()));
    const uint64_t inputs = (f + 1) * m.muscles.size();
    ASSERT_TRUE(wait_until(
        [&] { return spin(), first.counters().frames_in >= inputs && second.counters().frames_in >= inputs; }, kWait));
    ASSERT_TRUE(first.wait_idle(kWait) && second.wait_idle(kWait));
  }
  const size_t expected = frames * m.muscles.size();
  ASSERT_TRUE(wait_until([&] { return client.drain(), client.got.size() >= expected; }, kWait)) << client.got.size();
  EXPECT_EQ(client.received, expected);
  EXPECT_EQ(first.counters().fibre_sets_out + second.counters().fibre_sets_out, expected);
  for (const auto* node : {&first, &second}) {
    const auto c = node->counters();
    EXPECT_EQ(c.bad_samples + c.muscle_errors, 0u) << node->last_error();
    EXPECT_EQ(node->report().state, runtime::State::ready) << node->report().message;
  }
  EXPECT_NE(first.report().message.find("shard 1/2"), std::string::npos) << first.report().message;
}

// A second model revision that changes only the first muscle's fibre count and moves the
// second muscle (its surface and areas, by a dyadic shift): the first and every untouched
// muscle are decomposed again from the very basis kept from revision 1 (the same object), the
// moved one from a new basis, and every decomposition equals a cold one exactly.
TEST_P(FibresNodeOnBus, ANewRevisionReusesTheBasesOfUnchangedMuscles) {
  const fibres::FibresNodeOptions options{};
  Rig rig(writer_side(), reader_side(), options);
  ASSERT_TRUE(rig.start());
  ASSERT_GE(rig.model.muscles.size(), 3u);
  std::map<std::string, std::shared_ptr<const fibres::DecompositionBasis>> kept;
  for (const auto& mu : rig.model.muscles) {
    const auto d = rig.node.decomposition(mu.name);
    ASSERT_NE(d, nullptr) << mu.name;
    EXPECT_FALSE(d->reused_basis()) << mu.name;
    kept[mu.name] = d->basis();
  }
  EXPECT_EQ(rig.node.counters().bases_reused, 0u);

  auto next = rig.model;
  next.revision += 1;
  auto& recounted = next.muscles[0];
  recounted.fibre_count += 7;
  auto& moved = next.muscles[1];
  const Eigen::RowVector3d shift(0x1p-8, -0x1p-9, 0x1p-10);
  for (auto& part : next.meshes)
    if (part.name == moved.mesh_part) part.mesh.vertices.rowwise() += shift;
  for (auto* area : {&moved.origin_area, &moved.insertion_area})
    for (auto& l : *area) l.position += shift.transpose();
  rig.client.models.publish(next);
  ASSERT_TRUE(wait_until(
      [&] { return rig.node.spin_once(std::chrono::milliseconds(5)), rig.node.model()->revision == next.revision; },
      kWait));
  ASSERT_TRUE(rig.node.wait_idle(kWait));

  for (const auto& mu : rig.node.model()->muscles) {
    const auto d = rig.node.decomposition(mu.name);
    ASSERT_NE(d, nullptr) << mu.name << ": " << rig.node.last_error();
    const bool same_surface = mu.name != moved.name;
    EXPECT_EQ(d->reused_basis(), same_surface) << mu.name;
    EXPECT_EQ(d->basis() == kept.at(mu.name), same_surface) << mu.name;
    const auto cold = reference(*rig.node.model(), mu, options);
    EXPECT_EQ(d->rest().fibres, cold.fibres) << mu.name;
    EXPECT_EQ(d->rest().points, cold.points) << mu.name;
    EXPECT_EQ(d->rest().lengths, cold.lengths) << mu.name;
  }
  EXPECT_EQ(rig.node.decomposition(recounted.name)->rest().fibres, static_cast<int>(recounted.fibre_count));
  const auto c = rig.node.counters();
  EXPECT_EQ(c.bases_reused, rig.model.muscles.size() - 1);
  EXPECT_EQ(c.decompositions, 2 * rig.model.muscles.size());
  EXPECT_EQ(c.muscle_errors + c.bad_samples, 0u) << rig.node.last_error();
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, FibresNodeOnBus, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
