// msk-secure-peer: one participant of the security test in a process of its own (Cyclone DDS
// 0.10 gives every secured participant of a domain in one process the first one's
// permissions, and refuses an unsecured participant beside a secured one). Its identity is
// $MSK_DDS_SECURITY (none: unsecured).
//   msk-secure-peer VENDOR DOMAIN PARTITION CONFIG read TOPIC
//       prints "ready", then "sample N" for each sample taken; on SIGTERM "end received=N
//       writers=W topics=T1,T2" (the writers and topics it discovered from other participants).
//   msk-secure-peer VENDOR DOMAIN PARTITION CONFIG create-reader|create-writer TOPIC
//       prints "result: created" or "result: refused: WHY" and exits 0.
//   msk-secure-peer VENDOR DOMAIN PARTITION CONFIG writers SECONDS SERVICE...
//       reads status/services until it has every SERVICE's (at most SECONDS), then prints "writes SERVICE TOPIC,TOPIC,..." for each
//       service whose status it got: the topics of the writers its participant has (the
//       status writer's GUID prefix is the participant's).
// TOPIC is motion/regions, status/services, muscle/mesh or model/meshes (their wire types).
#include <bus/errors.hpp>
#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <bus/waitset.hpp>
#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>

namespace {

volatile std::sig_atomic_t g_stop = 0;

template <class T>
int read_until_stopped(bus::Participant& p, const std::string& topic, bus::QosProfile qos) {
  bus::Reader<T> reader(p, topic, qos);
  bus::WaitSet ws;
  ws.attach(reader);
  std::printf("ready\n");
  std::fflush(stdout);
  size_t received = 0;
  while (g_stop == 0) {
    ws.wait(std::chrono::milliseconds(50));
    while (reader.try_take()) std::printf("sample %zu\n", ++received), std::fflush(stdout);
  }
  std::set<std::string> topics;
  for (const auto& t : p.discovered_topics())
    if (t.topic != topic && !t.topic.starts_with("DCPS")) topics.insert(t.topic);  // not Cyclone's builtin readers
  std::string list;
  for (const auto& t : topics) list += (list.empty() ? "" : ",") + t;
  for (const auto& w : p.discovered_writers())
    std::fprintf(stderr, "writer %s %s reliable=%d transient_local=%d\n", w.topic.c_str(), w.type_name.c_str(),
                 w.reliability == bus::Reliability::reliable, w.durability == bus::Durability::transient_local);
  std::printf("end received=%zu writers=%zu topics=%s\n", received, p.discovered_writers().size(), list.c_str());
  return 0;
}

template <class T>
int try_create(bus::Participant& p, const std::string& topic, bus::QosProfile qos, bool writer) {
  try {
    if (writer)
      bus::Writer<T> w(p, topic, qos);
    else
      bus::Reader<T> r(p, topic, qos);
    std::printf("result: created\n");
  } catch (const bus::BusError& e) {
    std::printf("result: refused: %s\n", e.what());
  }
  return 0;
}

// The topics each service's participant writes, found by the GUID prefix of its status writer.
int print_writers(bus::Participant& p, int seconds, const std::set<std::string>& services) {
  bus::Reader<msk::wire::ServiceStatus> status(p, "status/services", bus::QosProfile::status);
  std::map<std::array<uint8_t, 12>, std::string> service_of;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  std::set<std::string> seen;
  while (std::chrono::steady_clock::now() < end && !std::includes(seen.begin(), seen.end(), services.begin(), services.end()))
    if (auto s = status.take(std::chrono::milliseconds(100))) {
      std::array<uint8_t, 12> prefix{};
      std::copy(s->info.writer.bytes.begin(), s->info.writer.bytes.begin() + 12, prefix.begin());
      service_of[prefix] = s->data.service;
      seen.insert(s->data.service);
    }
  std::map<std::string, std::set<std::string>> topics;
  for (const auto& w : p.discovered_writers()) {
    std::array<uint8_t, 12> prefix{};
    std::copy(w.guid.bytes.begin(), w.guid.bytes.begin() + 12, prefix.begin());
    if (auto it = service_of.find(prefix); it != service_of.end()) topics[it->second].insert(w.topic);
  }
  for (const auto& [service, list] : topics) {
    std::string line;
    for (const auto& t : list) line += (line.empty() ? "" : ",") + t;
    std::printf("writes %s %s\n", service.c_str(), line.c_str());
  }
  return 0;
}

template <class T>
int act(bus::Participant& p, const std::string& what, const std::string& topic, bus::QosProfile qos) {
  if (what == "read") return read_until_stopped<T>(p, topic, qos);
  return try_create<T>(p, topic, qos, what == "create-writer");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 7 || (argc > 7 && std::string(argv[5]) != "writers")) {
    std::fprintf(stderr, "usage: msk-secure-peer VENDOR DOMAIN PARTITION CONFIG read|create-reader|create-writer TOPIC\n"
                         "       msk-secure-peer VENDOR DOMAIN PARTITION CONFIG writers SECONDS SERVICE...\n");
    return 2;
  }
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  try {
    auto o = bus::options_from_environment({.vendor = bus::parse_vendor(argv[1]),
                                            .domain = static_cast<uint32_t>(std::atoi(argv[2])),
                                            .name = "msk-secure-peer",
                                            .config_file = argv[4],
                                            .partition = argv[3]});
    bus::Participant p(o);
    const std::string what = argv[5], topic = argv[6];
    if (what == "writers") return print_writers(p, std::atoi(argv[6]), std::set<std::string>(argv + 7, argv + argc));
    if (topic == "motion/regions") return act<msk::wire::RegionPoses>(p, what, topic, bus::QosProfile::stream);
    if (topic == "status/services") return act<msk::wire::ServiceStatus>(p, what, topic, bus::QosProfile::status);
    if (topic == "muscle/mesh") return act<msk::wire::DeformedMesh>(p, what, topic, bus::QosProfile::stream);
    if (topic == "model/meshes") return act<msk::wire::MeshPart>(p, what, topic, bus::QosProfile::model);
    std::fprintf(stderr, "msk-secure-peer: no type for topic '%s'\n", topic.c_str());
    return 2;
  } catch (const bus::BusError& e) {
    std::fprintf(stderr, "msk-secure-peer: %s\n", e.what());
    return 1;
  }
}
