// The recorder's controls and the player's options on the bus: topic allow/deny lists,
// pause/resume/split/stop over recorder/control, the snapshot window, and playback windows,
// topic filters, remapping and looping. Every vendor pair.
#include "recorder_test_support.hpp"

#include <recorder/bag_writer.hpp>
#include <recorder/recording.hpp>

#include <recorder_node/player.hpp>
#include <recorder_node/recorder_node.hpp>
#include <recorder_node/topic_readers.hpp>

#include <support/temp_dir.hpp>

#include <bus/reader.hpp>
#include <bus/untyped.hpp>
#include <bus/writer.hpp>
#include <mcap/reader.hpp>

#include <timing/clock.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <set>
#include <atomic>
#include <memory>
#include <thread>

namespace {

using namespace msk::testing;
using namespace msk::recorder;
using msk::recorder::testing::Tap;
using msk::recorder::testing::TestTopic;
using msk::wire::MarkerFrame;
using msk::wire::RecorderCommand;

using RecorderFeatures = BusPairTest;

const bus::QosSettings kStream = bus::keep_all(bus::qos_for(bus::QosProfile::stream));

/// Messages per topic in a recording.
std::map<std::string, size_t> counts(const std::vector<std::filesystem::path>& files) {
  std::map<std::string, size_t> out;
  read_recording(files, [&](const PlaybackSample& s) {
    ++out[s.stream->topic];
    return true;
  });
  return out;
}

void write_frames(bus::Writer<MarkerFrame>& w, int n, uint32_t seed) {
  for (int i = 0; i < n; ++i) w.write(msk::wire::testing::make_sample<MarkerFrame>(seed + static_cast<uint32_t>(i), 2));
}

TEST_P(RecorderFeatures, SelectionAndControlTopic) {
  msk::test_data::TempDir dir("recorder-control");
  bus::Writer<MarkerFrame> a(writer_side(), "rec/a", kStream), b(writer_side(), "rec/b", kStream),
      c(writer_side(), "other/c", kStream);
  bus::Participant recorder_side(test_options(GetParam().reader, partition()));
  Recorder recorder(recorder_side, RecorderOptions{.name = "ctl",
                                                   .topics = {.regexes = {"rec/.*"}, .exclude_topics = {"rec/b"}},
                                                   .bag = {.path = dir / "ctl.mcap"},
                                                   .discovery_period = std::chrono::milliseconds(20),
                                                   .publish_status = false});
  ASSERT_TRUE(a.wait_for_matched(1, kWait));
  ASSERT_TRUE(wait_until([&] { return recorder.counters().matched_writers >= 1; }, kWait));
  bus::Writer<RecorderCommand> control(writer_side(), topics::control, kStream);
  ASSERT_TRUE(control.wait_for_matched(1, kWait));
  const auto command = [&](const char* what, uint32_t id) {
    control.write({.recorder = "ctl", .request_id = id, .command = what, .argument = ""});
  };
  const auto counters = [&] { return recorder.counters(); };

  write_frames(a, 5, 1);
  write_frames(b, 5, 100);  // denied
  write_frames(c, 5, 200);  // not allowed
  ASSERT_TRUE(recorder.wait_for_written(5, kWait));
  command("pause", 1);
  ASSERT_TRUE(wait_until([&] { return counters().paused; }, kWait));
  write_frames(a, 3, 10);
  ASSERT_TRUE(wait_until([&] { return counters().skipped_paused == 3; }, kWait)) << counters().skipped_paused;
  command("resume", 2);
  ASSERT_TRUE(wait_until([&] { return !counters().paused; }, kWait));
  write_frames(a, 4, 20);
  ASSERT_TRUE(recorder.wait_for_written(9, kWait));
  command("split", 3);
  ASSERT_TRUE(wait_until([&] { return recorder.files().size() == 2; }, kWait));
  write_frames(a, 6, 30);
  ASSERT_TRUE(recorder.wait_for_written(15, kWait));
  control.write({.recorder = "someone-else", .request_id = 4, .command = "stop", .argument = ""});  // not ours
  command("stop", 5);
  ASSERT_TRUE(wait_until([&] { return counters().stopped; }, kWait));
  EXPECT_EQ(counters().commands, 4u);
  EXPECT_EQ(counters().topics, 1u);

  const auto files = recorder.files();
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[1], split_file_path(dir / "ctl.mcap", 1));
  EXPECT_EQ(counts({files[0]}), (std::map<std::string, size_t>{{"rec/a", 9}}));
  EXPECT_EQ(counts({files[1]}), (std::map<std::string, size_t>{{"rec/a", 6}}));
  EXPECT_EQ(recording_files(files[0]), files);
}

TEST_P(RecorderFeatures, AStopKeepsEverySampleItsReadersReceived) {
  msk::test_data::TempDir dir("recorder-stop");
  bus::Writer<MarkerFrame> w(writer_side(), "stop/burst", kStream);
  bus::Participant recorder_side(test_options(GetParam().reader, partition()));
  Recorder recorder(recorder_side, RecorderOptions{.name = "burst",
                                                   .bag = {.path = dir / "burst.mcap"},
                                                   .discovery_period = std::chrono::milliseconds(20),
                                                   .publish_status = false});
  ASSERT_TRUE(wait_until([&] { return recorder.counters().matched_writers >= 1; }, kWait));
  ASSERT_TRUE(w.wait_for_matched(1, kWait));
  write_frames(w, 1000, 1);
  // Acknowledged: every sample is in the recorder's reader, taken or not, when it is stopped.
  ASSERT_TRUE(w.wait_for_acknowledgments(kWait));
  recorder.stop();
  EXPECT_EQ(counts(recorder.files()), (std::map<std::string, size_t>{{"stop/burst", 1000}}));
}

// The recorder takes samples into the buffers of samples it has written (per topic): samples
// whose sizes go up and down still come out byte for byte, each with its own bytes.
TEST_P(RecorderFeatures, ReusedBuffersKeepEachSampleItsOwnBytes) {
  msk::test_data::TempDir dir("recorder-reuse");
  const TestTopic topic{.topic = "reuse/frames", .type_name = bus::type_support<MarkerFrame>().type_name};
  bus::Writer<MarkerFrame> w(writer_side(), topic.topic, kStream);
  Tap tap(reader_side(), {topic});
  bus::Participant recorder_side(test_options(GetParam().reader, partition()));
  Recorder recorder(recorder_side,
                    RecorderOptions{.name = "reuse",
                                    .bag = {.path = dir / "reuse.mcap", .chunk_size = uint64_t{8} * 1024},
                                    .discovery_period = std::chrono::milliseconds(20),
                                    .publish_status = false});
  ASSERT_TRUE(wait_until([&] { return recorder.counters().matched_writers >= 1; }, kWait));
  ASSERT_TRUE(w.wait_for_matched(2, kWait));
  ASSERT_TRUE(tap.wait_for_writers(1, kWait));
  constexpr uint32_t kSamples = 3000;
  for (uint32_t i = 0; i < kSamples; ++i) {
    w.write(msk::wire::testing::make_sample<MarkerFrame>(i, (i * 37) % 97));
    // Written so far, so their buffers are back for the samples that follow.
    if (i % 500 == 499) {
      ASSERT_TRUE(recorder.wait_for_written(i + 1, kWait)) << recorder.counters().written;
    }
  }
  ASSERT_TRUE(tap.wait_for(kSamples, kWait)) << tap.count();
  ASSERT_TRUE(recorder.wait_for_written(kSamples, kWait)) << recorder.counters().written;
  recorder.stop();
  const auto recorded = msk::recorder::testing::recorded_log(recorder.files());
  EXPECT_EQ(recorded.total(), kSamples);
  EXPECT_TRUE(recorded.same_streams_as(tap.log())) << recorded.difference(tap.log());
}

// Uncompressed, a large sample's buffer goes into the file as it is (laid into the chunk's
// writev) and back to the bus thread once on disk: samples above and below that size, through
// reused buffers, still come out byte for byte, each with its own bytes.
TEST_P(RecorderFeatures, LargeSamplesLaidIntoTheFileFromTheirOwnBuffers) {
  msk::test_data::TempDir dir("recorder-gather");
  using msk::wire::DeformedMesh;
  const TestTopic topic{.topic = "gather/meshes", .type_name = bus::type_support<DeformedMesh>().type_name};
  bus::Writer<DeformedMesh> w(writer_side(), topic.topic, kStream);
  Tap tap(reader_side(), {topic});
  bus::Participant recorder_side(test_options(GetParam().reader, partition()));
  Recorder recorder(recorder_side, RecorderOptions{.name = "gather",
                                                   .bag = {.path = dir / "gather.mcap",
                                                           .compression = mcap::Compression::none,
                                                           .chunk_size = 1u << 20},
                                                   .discovery_period = std::chrono::milliseconds(20),
                                                   .publish_status = false});
  ASSERT_TRUE(wait_until([&] { return recorder.counters().matched_writers >= 1; }, kWait));
  ASSERT_TRUE(w.wait_for_matched(2, kWait));
  ASSERT_TRUE(tap.wait_for_writers(1, kWait));
  constexpr uint32_t kSamples = 240;
  for (uint32_t i = 0; i < kSamples; ++i) {
    // 30 KB to 200 KB: copied and kept samples interleave in one chunk.
    w.write(msk::wire::testing::make_sample<DeformedMesh>(i, 2000 + (i * 3571) % 9000));
    if (i % 60 == 59) {
      ASSERT_TRUE(recorder.wait_for_written(i + 1, kWait)) << recorder.counters().written;
    }
  }
  ASSERT_TRUE(tap.wait_for(kSamples, kWait)) << tap.count();
  ASSERT_TRUE(recorder.wait_for_written(kSamples, kWait)) << recorder.counters().written;
  recorder.stop();
  EXPECT_FALSE(recorder.error().has_value());
  const auto recorded = msk::recorder::testing::recorded_log(recorder.files());
  EXPECT_EQ(recorded.total(), kSamples);
  EXPECT_TRUE(recorded.same_streams_as(tap.log())) << recorded.difference(tap.log());
  EXPECT_EQ(mcap::scan(recorder.files().front(), [](const mcap::Channel&, const mcap::Message&) {}).messages, kSamples);
}

// A backlog longer than one take is taken a bounded share at a time (so the disk thread gets
// samples and gives buffers back meanwhile): every sample once, in its writer's order.
TEST_P(RecorderFeatures, ABacklogIsTakenInBoundedSharesInOrder) {
  bus::Writer<MarkerFrame> w(writer_side(), "backlog/frames", kStream);
  bus::Participant recorder_side(test_options(GetParam().reader, partition()));
  TopicReaders readers(recorder_side, TopicSelection({.topics = {"backlog/frames"}}), {});
  ASSERT_TRUE(wait_until(
      [&] {
        readers.discover(nullptr);
        return readers.topics() == 1;
      },
      kWait));
  ASSERT_TRUE(w.wait_for_matched(1, kWait));
  ASSERT_TRUE(wait_until([&] { return readers.matched_writers() >= 1; }, kWait));
  constexpr uint32_t kSamples = 10000;  // past two takes' worth
  MarkerFrame frame = msk::wire::testing::make_sample<MarkerFrame>(1, 3);
  for (uint32_t i = 0; i < kSamples; ++i) {
    frame.header.frame_index = i;
    w.write(frame);
  }
  ASSERT_TRUE(w.wait_for_acknowledgments(kWait));  // the whole backlog is in the reader
  // Each frame's bytes are its own (the frame index); the writer's order is its source stamps.
  std::set<std::vector<std::byte>> distinct;
  std::vector<int64_t> stamps;
  std::vector<SpareBuffer> spares;
  size_t bounded_takes = 0;
  ASSERT_TRUE(wait_until(
      [&] {
        const size_t n = readers.take_all(spares, [&](std::vector<RecordedSample>& batch) {
          for (RecordedSample& s : batch) {
            distinct.insert(s.cdr);
            stamps.push_back(s.source_ns);
            spares.emplace_back(s.stream, std::move(s.cdr));  // taken into again, as the disk thread does
          }
        });
        EXPECT_LE(n, 4096u);
        if (readers.more_waiting()) ++bounded_takes;
        return stamps.size() >= kSamples;
      },
      kWait))
      << stamps.size();
  EXPECT_GE(bounded_takes, 2u);
  EXPECT_EQ(stamps.size(), kSamples);
  EXPECT_EQ(distinct.size(), kSamples);
  EXPECT_TRUE(std::is_sorted(stamps.begin(), stamps.end()));
}

TEST_P(RecorderFeatures, ReadyOnlyOnceTheNamedTopicsHaveAWriter) {
  msk::test_data::TempDir dir("recorder-ready");
  bus::Reader<msk::wire::ServiceStatus> statuses(writer_side(), "status/services", bus::QosProfile::status);
  bus::Participant recorder_side(test_options(GetParam().reader, partition()));
  Recorder recorder(recorder_side, RecorderOptions{.name = "gate",
                                                   .topics = {.topics = {"gate/frames"}},
                                                   .bag = {.path = dir / "gate.mcap"},
                                                   .discovery_period = std::chrono::milliseconds(20),
                                                   .ready_when_matched = {"gate/frames"},
                                                   .control = false});
  std::optional<msk::wire::ServiceStatus> newest;
  const auto state_is = [&](msk::wire::ServiceState state) {
    return wait_until(
        [&] {
          while (auto s = statuses.try_take())
            if (s->data.service == "recorder") newest = s->data;
          return newest && newest->state == state;
        },
        kWait);
  };
  ASSERT_TRUE(state_is(msk::wire::ServiceState::SERVICE_STARTING));
  EXPECT_EQ(newest->message, "waiting for writers of gate/frames");
  bus::Writer<MarkerFrame> w(writer_side(), "gate/frames", kStream);
  ASSERT_TRUE(state_is(msk::wire::ServiceState::SERVICE_READY)) << newest->message;
}

TEST_P(RecorderFeatures, SnapshotKeepsTheNewestWindow) {
  msk::test_data::TempDir dir("recorder-snapshot");
  bus::Writer<MarkerFrame> w(writer_side(), "rec/snap", kStream);
  bus::Participant recorder_side(test_options(GetParam().reader, partition()));
  // The log time the window ages samples by, moved by the test.
  auto log_now = std::make_shared<std::atomic<int64_t>>(1'700'000'000'000'000'000);
  Recorder recorder(recorder_side, RecorderOptions{.bag = {.path = dir / "snap.mcap"},
                                                   .snapshot_window = std::chrono::milliseconds(300),
                                                   .discovery_period = std::chrono::milliseconds(20),
                                                   .control = false,
                                                   .publish_status = false,
                                                   .log_clock = [log_now] { return log_now->load(); }});
  ASSERT_TRUE(w.wait_for_matched(1, kWait));
  ASSERT_TRUE(wait_until([&] { return recorder.counters().matched_writers >= 1; }, kWait));
  write_frames(w, 4, 1);
  ASSERT_TRUE(recorder.wait_for_written(4, kWait));
  EXPECT_TRUE(recorder.files().empty());                        // nothing on disk until asked
  log_now->fetch_add(600'000'000);  // the first batch ages out of the window
  write_frames(w, 7, 50);
  ASSERT_TRUE(recorder.wait_for_written(11, kWait));
  recorder.snapshot((dir / "window.mcap").string());
  ASSERT_TRUE(wait_until([&] { return recorder.counters().snapshots == 1; }, kWait));
  EXPECT_EQ(counts({dir / "window.mcap"}), (std::map<std::string, size_t>{{"rec/snap", 7}}));
}

/// The CDR of `n` MarkerFrame samples, as a vendor puts them on the wire.
std::vector<std::vector<std::byte>> serialized_frames(bus::Vendor vendor, int n) {
  const auto partition = unique_partition();
  bus::Participant pub(test_options(vendor, partition)), sub(test_options(vendor, partition));
  bus::Writer<MarkerFrame> w(pub, "rec/serialize", kStream);
  bus::UntypedReader r(sub, "rec/serialize", "msk::MarkerFrame", kStream);
  EXPECT_TRUE(w.wait_for_matched(1, kWait) && r.wait_for_matched(1, kWait));
  write_frames(w, n, 1);
  std::vector<std::vector<std::byte>> out;
  while (out.size() < static_cast<size_t>(n)) {
    auto s = r.take(kWait);
    if (!s) break;
    out.push_back(std::move(s->cdr));
  }
  EXPECT_EQ(out.size(), static_cast<size_t>(n));
  return out;
}

/// A 40-sample recording, 5 ms apart, every 4th sample on rec/y, the others on rec/x, after
/// two samples of a transient-local stream (written with a BagWriter, no recorder).
std::filesystem::path make_recording(const msk::test_data::TempDir& dir, bus::Vendor vendor) {
  auto path = dir / "play.mcap";
  const auto cdr = serialized_frames(vendor, 40);
  BagWriter bag(BagOptions{.path = path});
  StreamInfo s{.topic = "rec/x", .type_name = "msk::MarkerFrame", .qos = kStream};
  s.writer.bytes[0] = 1;
  const uint32_t x = bag.add_stream(s);
  s.topic = "rec/y";
  s.writer.bytes[0] = 2;
  const uint32_t y = bag.add_stream(s);
  s.topic = "rec/ModelInfo";  // a transient-local stream (the tap reads it so)
  s.writer.bytes[0] = 3;
  s.qos.durability = bus::Durability::transient_local;
  const uint32_t model = bag.add_stream(s);
  const int64_t t0 = bus::now_ns();
  for (uint32_t i = 0; i < 2; ++i) bag.write({.stream = model, .receive_ns = t0, .source_ns = t0, .cdr = cdr[i]});
  for (uint32_t i = 0; i < cdr.size(); ++i)
    bag.write({.stream = i % 4 == 0 ? y : x,
               .receive_ns = t0 + static_cast<int64_t>(i) * 5'000'000,
               .source_ns = t0,
               .sequence = i + 1,
               // Sample 7 is damaged: a CDR header and 2 bytes, not a MarkerFrame.
               .cdr = i == 7 ? std::vector<std::byte>(cdr[i].begin(), cdr[i].begin() + 6) : cdr[i]});
  bag.close();
  return path;
}

TEST_P(RecorderFeatures, ThePlayerKeepsTheRecordedTimingScaledByTheRate) {
  msk::test_data::TempDir dir("recorder-timing");
  const auto file = make_recording(dir, GetParam().writer);
  // A clock that jumps to each due time: the schedule, checked to the nanosecond, without
  // waiting it out (its accuracy in real time is bench/recorder/replay_bench.cpp's).
  msk::timing::ManualClock clock;
  std::vector<msk::timing::TimePoint> dues;
  Player player(writer_side(), {file},
                PlayOptions{.rate = 2,
                            .topics = {.topics = {"rec/x"}},
                            .remap = {{"rec/x", "unread/x"}},
                            .clock = {.now = clock.clock(), .wait_until = [&](msk::timing::TimePoint due) {
                                        dues.push_back(due);
                                        if (due > clock.now()) clock.advance(due - clock.now());
                                      }}});
  const PlayReport report = player.play();
  // rec/x holds samples 1..39 but every fourth, recorded 5 ms apart: at rate 2, 2.5 ms apart.
  std::vector<std::chrono::nanoseconds> expected, got;
  for (int64_t i = 1; i < 40; ++i)
    if (i % 4 != 0) expected.emplace_back((i - 1) * 2'500'000);
  for (const auto& due : dues) got.push_back(due - dues.front());
  EXPECT_EQ(got, expected);
  EXPECT_EQ(report.published + report.bad_samples, 30u);
  EXPECT_EQ(report.timing_error_max_ns, 0.0) << "a sample went out after its due time on the manual clock";
}

TEST_P(RecorderFeatures, PlayerWindowFilterRemapAndLoop) {
  msk::test_data::TempDir dir("recorder-play");
  const auto file = make_recording(dir, GetParam().writer);
  bus::Participant consumer_side(test_options(GetParam().reader, partition()));
  // rec/x remapped to replay/x; rec/y filtered out; the window is [50 ms, 150 ms] of 195 ms.
  Tap tap(consumer_side, {TestTopic{"replay/x", "msk::MarkerFrame"}, TestTopic{"rec/y", "msk::MarkerFrame"},
                          TestTopic{"rec/ModelInfo", "msk::MarkerFrame"}});
  Player windowed(writer_side(), {file},
                  PlayOptions{.as_fast_as_possible = true,
                              .start_offset = std::chrono::milliseconds(50),
                              .end_offset = std::chrono::milliseconds(150),
                              .topics = {.exclude_topics = {"rec/y"}},
                              .remap = {{"rec/x", "replay/x"}},
                              .wait_for_readers = kWait});
  // Both ends matched before playing: the player sees the tap's readers before they see its
  // writers, and a volatile reader drops what comes before it has (replay/x, rec/ModelInfo).
  ASSERT_TRUE(tap.wait_for_writers(2, kWait));
  const PlayReport once = windowed.play();
  // The two model samples recorded before the window go first; then samples 10..30 lie in
  // the window, of which 12, 16, .., 28 are rec/y: 21 - 5 = 16 on rec/x.
  EXPECT_EQ(once.transient_local_first, 2u);
  EXPECT_EQ(once.published, 18u);
  EXPECT_EQ(once.writers, 2u);
  ASSERT_TRUE(tap.wait_for(18, kWait)) << tap.count();
  EXPECT_EQ(tap.log().by_topic().count("rec/y"), 0u);
  EXPECT_EQ(tap.log().by_topic().at("rec/ModelInfo").begin()->size(), 2u);

  // The damaged sample 7: Cyclone checks serialized samples against the type and refuses it
  // (counted, named, the rest played); Fast DDS passes bytes on unchecked.
  Player damaged(
      writer_side(), {file},
      PlayOptions{.as_fast_as_possible = true, .topics = {.topics = {"rec/x"}}, .remap = {{"rec/x", "unread/x"}}});
  const PlayReport bad = damaged.play();
  EXPECT_EQ(bad.published + bad.bad_samples, 30u);
  if (GetParam().writer == bus::Vendor::cyclone) {
    EXPECT_EQ(bad.bad_samples, 1u);
    EXPECT_NE(bad.first_bad_sample.find("rec/x"), std::string::npos) << bad.first_bad_sample;
  }

  std::atomic<bool> stop{false};
  Player looping(writer_side(), {file},
                 PlayOptions{.as_fast_as_possible = true,
                             .loop = true,
                             .topics = {.topics = {"rec/x"}},
                             .remap = {{"rec/x", "replay/x"}},
                             .wait_for_readers = kWait});
  std::thread stopper([&] {
    wait_until([&] { return tap.count() >= 18 + 2 * 30; }, kWait);
    stop = true;
  });
  const PlayReport looped = looping.play(&stop);
  stopper.join();
  EXPECT_GE(looped.loops, 2u);
  EXPECT_GE(looped.published, 60u);

  EXPECT_THROW(Player(writer_side(), {file}, PlayOptions{.rate = 0}), RecorderError);
  EXPECT_THROW(Player(writer_side(), {file}, PlayOptions{.topics = {.topics = {"nothing/here"}}}), RecorderError);
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, RecorderFeatures, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
