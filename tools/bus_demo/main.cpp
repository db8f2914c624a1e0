// msk-bus-demo: a publisher and a subscriber of motion frames on the bus, one per
// process, so the main README command shows samples flowing between vendors.
#include <bus/errors.hpp>
#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <bus/writer.hpp>
#include <cli/bus_flags.hpp>
#include <wire/types.hpp>

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <thread>

namespace {

msk::wire::MarkerFrame make_frame(const std::string& subject, uint64_t index, size_t markers) {
  msk::wire::MarkerFrame f;
  f.subject = subject;
  f.header.frame_index = index;
  f.header.source_stamp_ns = bus::now_ns();
  f.header.model_revision = 1;
  for (size_t m = 0; m < markers; ++m) {
    const double phase = 0.1 * static_cast<double>(index) + static_cast<double>(m);
    f.positions.insert(f.positions.end(), {static_cast<float>(std::cos(phase)), static_cast<float>(std::sin(phase)),
                                           static_cast<float>(m) * 0.1f});
    f.valid.push_back(m % 7 != 3 || index % 5 != 0);  // a marker drops out now and then
  }
  return f;
}

int publish(const bus::ParticipantOptions& opts, const std::string& topic, int frames, double rate_hz,
            int wait_readers) {
  bus::Participant participant(opts);
  bus::Writer<msk::wire::MarkerFrame> writer(participant, topic, bus::QosProfile::stream);
  if (wait_readers > 0 && !writer.wait_for_matched(static_cast<size_t>(wait_readers), std::chrono::seconds(20))) {
    std::fprintf(stderr, "publisher: no subscriber matched on '%s' within 20 s\n", topic.c_str());
    return 2;
  }
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < frames; ++i) {
    writer.write(make_frame("phantom", static_cast<uint64_t>(i), 12));
    std::printf("publisher[%s]: sent frame %d\n", std::string(bus::to_string(opts.vendor)).c_str(), i);
    std::fflush(stdout);
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    std::this_thread::sleep_until(next);
  }
  return 0;
}

int subscribe(const bus::ParticipantOptions& opts, const std::string& topic, int frames, double timeout_s) {
  bus::Participant participant(opts);
  bus::Reader<msk::wire::MarkerFrame> reader(participant, topic, bus::QosProfile::stream);
  int received = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (received < frames && std::chrono::steady_clock::now() < deadline) {
    auto r = reader.take(std::chrono::milliseconds(200));
    if (!r) continue;
    size_t valid = 0;
    for (bool v : r->data.valid) valid += v ? 1 : 0;
    const double latency_us = static_cast<double>(r->info.receive_stamp_ns - r->data.header.source_stamp_ns) / 1e3;
    std::printf("subscriber[%s]: frame %llu of '%s', %zu/%zu markers valid, latency %.0f us\n",
                std::string(bus::to_string(opts.vendor)).c_str(),
                static_cast<unsigned long long>(r->data.header.frame_index), r->data.subject.c_str(), valid,
                r->data.valid.size(), latency_us);
    std::fflush(stdout);
    ++received;
  }
  std::printf("subscriber: received %d of %d frames\n", received, frames);
  return received > 0 ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Publishes or subscribes to motion/markers on the msk bus"};
  std::string role = "publish", topic = "motion/markers";
  msk::cli::BusFlags bus_flags;
  int frames = 20, wait_readers = 1;
  double rate = 20.0, timeout = 30.0;
  app.add_option("role", role, "publish or subscribe")->check(CLI::IsMember({"publish", "subscribe"}));
  bus_flags.add_to(app);
  app.add_option("--topic", topic, "topic name");
  app.add_option("--frames", frames, "frames to send / receive");
  app.add_option("--rate", rate, "frames per second (publisher)")->check(CLI::PositiveNumber);
  app.add_option("--wait-readers", wait_readers, "readers to wait for before sending (publisher)");
  app.add_option("--timeout", timeout, "seconds to wait for frames (subscriber)");
  CLI11_PARSE(app, argc, argv);
  try {
    const bus::ParticipantOptions opts = bus_flags.participant("msk-bus-demo-" + role);
    return role == "publish" ? publish(opts, topic, frames, rate, wait_readers)
                             : subscribe(opts, topic, frames, timeout);
  } catch (const bus::BusError& e) {
    std::fprintf(stderr, "msk-bus-demo: %s\n", e.what());
    return 1;
  }
}
