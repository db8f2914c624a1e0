// A slow reader never holds a writer up, on every vendor pair. A writer streams one muscle's
// deformed surface at 200 Hz (as msk-wrapping does) to a reader in this process and to an
// msk-fibres process, which is stopped (SIGSTOP) for 1.5 s mid-stream and then resumed:
// - live (the default): every write returns at once and the reader here gets every frame;
//   msk-fibres loses frames while stopped and counts them on its status (frames_missed), so
//   that what it took and what it missed add up to what was sent;
// - lossless: nothing is lost for msk-fibres either; it gets every frame once resumed.
// (1.5 s is under the 2 s participant lease: a reader stopped for longer is taken for gone.)
#include <harness/bus_fixture.hpp>
#include <harness/status_board.hpp>

#include <bus/reader.hpp>
#include <bus/topics.hpp>
#include <bus/writer.hpp>
#include <model_bus/model_bus.hpp>
#include <model/phantom.hpp>
#include <process/child_process.hpp>
#include <wire/types.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <map>
#include <thread>

#ifndef MSK_FIBRES
#error "MSK_FIBRES must name the msk-fibres executable"
#endif

namespace {

using namespace msk::testing;
using namespace msk;
using process::ChildProcess;
using process::ChildSpec;
using process::ChildStdout;

constexpr uint64_t kFrames = 500;
constexpr uint64_t kStopAt = 100, kResumeAt = 400;  // 300 frames: 1.5 s at 200 Hz

struct Case {
  VendorPair pair;
  bus::StreamMode mode;
};

std::string case_name(const ::testing::TestParamInfo<Case>& info) {
  return info.param.pair.name() + "_" + bus::to_string(info.param.mode);
}

std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (const auto& p : all_vendor_pairs())
    for (auto m : {bus::StreamMode::live, bus::StreamMode::lossless}) out.push_back({p, m});
  return out;
}

using BackPressure = ::testing::TestWithParam<Case>;

wire::DeformedMesh rest_surface(const model::PatientModel& m, const model::Muscle& muscle) {
  wire::DeformedMesh out{.subject = m.subject, .muscle = muscle.name};
  const auto& v = m.find_mesh(muscle.mesh_part)->mesh.vertices;
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    for (int k = 0; k < 3; ++k) out.vertices.push_back(static_cast<float>(v(i, k)));
  return out;
}

TEST_P(BackPressure, AStoppedReaderNeverHoldsTheWriterUp) {
  const auto [pair, mode] = GetParam();
  const auto partition = unique_partition();
  bus::Participant writer_side(test_options(pair.writer, partition, mode)),
      reader_side(test_options(pair.reader, partition, mode));
  // Live: muscles of 8000 vertices (96 kB a frame), so the 300 frames a stopped reader misses
  // are far more than its socket buffers (4 MB) hold while it is stopped. Lossless: the
  // phantom's own 320 (4 kB); with 96 kB frames a Cyclone DDS writer gives up on a reader
  // stopped for 1.5 s (README.md, "Slow readers").
  const auto model = mode == bus::StreamMode::live
                         ? model::make_phantom_model({.muscle_rings = 80, .muscle_segments = 100})
                         : model::make_phantom_model();
  model::ModelPublisher models(writer_side);
  models.publish(model);
  ChildProcess fibres(ChildSpec{
      .program = MSK_FIBRES,
      .args = {"--vendor", std::string(bus::to_string(pair.reader)), "--domain", std::to_string(test_domain()),
               "--partition", partition, "--config", loopback_config(pair.reader), "--stream-mode",
               bus::to_string(mode), "--model-subject", model.subject, "--quiet"},
      .env = {"MSK_SERVICE_NAME=stalled-fibres"},
      .out = ChildStdout::to_stderr});
  // Lossless, msk-fibres is ready only once its reader has matched this writer.
  bus::Writer<wire::DeformedMesh> writer(writer_side, bus::topics::meshes, bus::QosProfile::stream, 64);
  StatusBoard board(reader_side);
  auto status = [&] { return board.get("stalled-fibres"); };
  ASSERT_TRUE(wait_until([&] { return status() && status()->state == wire::ServiceState::SERVICE_READY; }, kWait))
      << "msk-fibres never decomposed the phantom";

  bus::Reader<wire::DeformedMesh> healthy(reader_side, bus::topics::meshes,
                                          bus::keep_all(bus::qos_for(bus::QosProfile::stream)));
  ASSERT_TRUE(writer.wait_for_matched(2, kWait));
  ASSERT_TRUE(healthy.wait_for_matched(1, kWait));
  std::atomic<bool> done{false};
  std::atomic<uint64_t> taken{0};
  std::thread taker([&] {
    while (!done)
      if (healthy.take(std::chrono::milliseconds(20))) ++taken;
  });

  auto sample = rest_surface(model, model.muscles.front());
  sample.header.model_revision = model.revision;
  size_t refused = 0;
  const auto start = std::chrono::steady_clock::now();
  for (uint64_t f = 0; f < kFrames; ++f) {
    if (f == kStopAt) ::kill(fibres.pid(), SIGSTOP);
    if (f == kResumeAt) ::kill(fibres.pid(), SIGCONT);
    std::this_thread::sleep_until(start + std::chrono::microseconds(5000 * f));  // 200 Hz
    sample.header.frame_index = f;
    sample.header.source_stamp_ns = bus::now_ns();
    try {
      writer.write(sample);
    } catch (const bus::BusError& e) {
      ++refused;
      ADD_FAILURE() << "frame " << f << ": " << e.what();
    }
  }
  const bool all_here = wait_until([&] { return taken.load() >= kFrames; }, kWait);
  done = true;
  taker.join();
  EXPECT_EQ(refused, 0u);
  EXPECT_EQ(writer.dropped(), 0u);
  EXPECT_TRUE(all_here) << taken.load() << " of " << kFrames << " frames reached the reader that kept up";

  // msk-fibres, resumed: what it took and what it counts missed add up to what was sent.
  const bool settled = wait_until(
      [&] {
        const auto* s = status();
        return s && s->frames_in + s->frames_missed >= kFrames;
      },
      kWait);
  const auto* s = status();
  ASSERT_NE(s, nullptr);
  EXPECT_TRUE(settled) << s->frames_in << " taken + " << s->frames_missed << " missed of " << kFrames;
  EXPECT_EQ(s->frames_in + s->frames_missed, kFrames);
  if (mode == bus::StreamMode::live) {
    EXPECT_GT(s->frames_missed, 0u) << "a reader stopped for 300 frames of a keep-last 64 stream lost none";
  } else {
    EXPECT_EQ(s->frames_missed, 0u);
    EXPECT_EQ(s->frames_in, kFrames);
  }
  std::printf("back pressure (%s): msk-fibres took %llu, missed %llu of %llu frames\n", bus::to_string(mode),
              static_cast<unsigned long long>(s->frames_in), static_cast<unsigned long long>(s->frames_missed),
              static_cast<unsigned long long>(kFrames));
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, BackPressure, ::testing::ValuesIn(all_cases()), case_name);

}  // namespace
