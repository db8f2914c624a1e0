// msk-secure-peer: one participant of the security test in a process of its own (Cyclone DDS
// 0.10 gives every secured participant of a domain in one process the first one's
// permissions, and refuses an unsecured participant beside a secured one). Its identity is
// $MSK_DDS_SECURITY (none: unsecured).
//   msk-secure-peer VENDOR DOMAIN PARTITION CONFIG read TOPIC
//       prints "ready", then "sample N" for each sample taken; on SIGTERM "end received=N
//       writers=W topics=T1,T2" (the writers and topics it discovered from other participants).
//   msk-secure-peer VENDOR DOMAIN PARTITION CONFIG create-reader|create-writer TOPIC
//       prints "result: created" or "result: refused: WHY" and exits 0.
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
#include <functional>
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

template <class T>
int act(bus::Participant& p, const std::string& what, const std::string& topic, bus::QosProfile qos) {
  if (what == "read") return read_until_stopped<T>(p, topic, qos);
  return try_create<T>(p, topic, qos, what == "create-writer");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: msk-secure-peer VENDOR DOMAIN PARTITION CONFIG read|create-reader|create-writer TOPIC\n");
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
