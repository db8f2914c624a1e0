// msk-wire-echo: for every topic type of the wire contract, takes samples from
// "echo_in/<type>" and writes them back unchanged on "echo_out/<type>". The
// cross-process round-trip test runs it as the other process.
#include <bus/errors.hpp>
#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <bus/waitset.hpp>
#include <bus/writer.hpp>
#include <wire/testing.hpp>
#include <wire/types.hpp>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <tuple>

namespace {

volatile std::sig_atomic_t g_stop = 0;

template <class T>
struct Echo {
  Echo(bus::Participant& p)
      : reader(p, topic("echo_in/"), bus::QosProfile::model), writer(p, topic("echo_out/"), bus::QosProfile::model) {}
  static std::string topic(std::string prefix) {
    for (char c : std::string(bus::type_support<T>().type_name)) prefix += c == ':' ? '_' : c;
    return prefix;
  }
  void pump() {
    while (auto r = reader.try_take()) writer.write(r->data, r->info.source_stamp_ns);
  }
  bus::Reader<T> reader;
  bus::Writer<T> writer;
};

template <class... T>
int run(bus::Participant& participant) {
  auto echoes = std::make_tuple(std::make_unique<Echo<T>>(participant)...);
  bus::WaitSet ws;
  std::apply([&](auto&... e) { (ws.attach(e->reader), ...); }, echoes);
  std::printf("echo ready\n");
  std::fflush(stdout);
  while (g_stop == 0) {
    ws.wait(std::chrono::milliseconds(100));
    std::apply([](auto&... e) { (e->pump(), ...); }, echoes);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: msk-wire-echo VENDOR DOMAIN PARTITION CONFIG\n");
    return 2;
  }
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  std::signal(SIGINT, [](int) { g_stop = 1; });
  try {
    bus::Participant participant({.vendor = bus::parse_vendor(argv[1]),
                                  .domain = static_cast<uint32_t>(std::atoi(argv[2])),
                                  .name = "msk-wire-echo",
                                  .config_file = argv[4],
                                  .partition = argv[3]});
    return run<MSK_WIRE_TOPIC_TYPES>(participant);
  } catch (const bus::BusError& e) {
    std::fprintf(stderr, "msk-wire-echo: %s\n", e.what());
    return 1;
  }
}
