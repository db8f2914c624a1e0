// The viewer bridge's added latency (browser receive vs a plain bus reader), and serve mode.
#include "latency_bench.hpp"

#include "common.hpp"
#include "frame_feed.hpp"
#include "json_line.hpp"
#include "stats.hpp"

#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <model_bus/model_bus.hpp>
#include <viewer_node/foxglove_channels.hpp>
#include <viewer_node/viewer_bridge.hpp>
#include <viewer_node/viewer_client.hpp>
#include <viewer_node/viewer_server.hpp>
#include <viewer/message.hpp>

#include <atomic>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace bench {

namespace {

using Key = std::tuple<std::string, std::string, uint64_t>;  // item kind, muscle, frame
constexpr uint64_t warm_up_frames = 20;

/// The bridge, its server (the page's protocol and Foxglove's, as msk-viewer) and its spinning
/// thread.
struct Bridge {
  Bridge(const bus::Participant& p, uint16_t port, const std::string& web_root)
      : bridge(p, scene, problems), server(scene, problems, options(port, web_root), &foxglove) {
    bridge.feed(foxglove);
    bridge.on_change([this] { server.notify(); });
    foxglove.on_change([this](uint32_t channel, const std::string& key) { server.notify_foxglove(channel, key); });
    spinner = std::thread([this] {
      while (!stop) bridge.spin_once(std::chrono::milliseconds(100));
    });
  }
  ~Bridge() {
    stop = true;
    spinner.join();
  }
  static msk::viewer::ServerOptions options(uint16_t port, const std::string& web_root) {
    // Without the page the bench measures the protocol only.
    return {.port = port,
            .web_root = web_root.empty() ? std::filesystem::temp_directory_path() : std::filesystem::path(web_root)};
  }
  msk::viewer::Scene scene;
  msk::viewer::ProblemLog problems;
  msk::viewer::FoxgloveChannels foxglove;
  msk::viewer::ViewerBridge bridge;
  msk::viewer::ViewerServer server;
  std::atomic<bool> stop{false};
  std::thread spinner;
};

/// Source stamp to take, per item, by a plain reader of the same topics.
class PeerReaders {
 public:
  explicit PeerReaders(const bus::Participant& p)
      : poses_(p, msk::viewer::topics::regions, bus::qos_for(bus::QosProfile::stream, 8)),
        meshes_(p, msk::viewer::topics::meshes, bus::qos_for(bus::QosProfile::stream, 8)),
        fibres_(p, msk::viewer::topics::fibres, bus::qos_for(bus::QosProfile::stream, 8)) {
    poses_.on_data_inline([this](auto&& r) { record({"poses", "", r.data.header.frame_index}, r.data.header); });
    meshes_.on_data_inline([this](auto&& r) {
      record({"meshes", r.data.muscle, r.data.header.frame_index}, r.data.header);
    });
    fibres_.on_data_inline([this](auto&& r) {
      record({"fibres", r.data.muscle, r.data.header.frame_index}, r.data.header);
    });
  }
  std::map<Key, double> latencies_ms() const {
    std::lock_guard lock(mutex_);
    return latency_ms_;
  }

 private:
  void record(Key key, const msk::wire::FrameHeader& h) {
    const double ms = static_cast<double>(bus::now_ns() - h.source_stamp_ns) * 1e-6;
    std::lock_guard lock(mutex_);
    latency_ms_[std::move(key)] = ms;
  }
  mutable std::mutex mutex_;
  std::map<Key, double> latency_ms_;
  bus::Reader<msk::wire::RegionPoses> poses_;
  bus::Reader<msk::wire::DeformedMesh> meshes_;
  bus::Reader<msk::wire::FibreSet> fibres_;
};

/// Source stamp to receive, per item of every frame message the client got.
std::map<Key, double> browser_latencies_ms(msk::viewer::ViewerClient& client, uint64_t& messages, uint64_t& bytes) {
  std::map<Key, double> out;
  while (auto m = client.next(std::chrono::milliseconds(500))) {
    const auto parsed = msk::viewer::parse_message(std::as_bytes(std::span(m->bytes.data(), m->bytes.size())));
    const auto& h = parsed.header;
    if (h["type"] != "frame") continue;
    ++messages;
    bytes += m->bytes.size();
    const double receive_ms = static_cast<double>(m->receive_ns) * 1e-6;
    if (h.contains("poses"))
      out[{"poses", "", h["poses"]["frame"].get<uint64_t>()}] =
          receive_ms - h["poses"]["source_stamp_ms"].get<double>();
    for (const char* kind : {"meshes", "fibres"})
      for (const auto& item : h.value(kind, nlohmann::json::array()))
        out[{kind, item["muscle"].get<std::string>(), item["frame"].get<uint64_t>()}] =
            receive_ms - item["source_stamp_ms"].get<double>();
  }
  return out;
}

void publish_paced(FrameFeed& feed, uint64_t frames, double rate_hz, double seconds) {
  const auto period = std::chrono::duration<double>(1.0 / rate_hz);
  const auto start = std::chrono::steady_clock::now();
  for (uint64_t f = 1; frames == 0 || f <= frames; ++f) {
    std::this_thread::sleep_until(start +
                                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * double(f)));
    feed.publish(f);
    if (seconds > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(seconds)) break;
  }
}

bus::ParticipantOptions options_for(const ViewerBenchConfig& c, const std::string& partition, const char* name) {
  return participant_options(
      {.vendor = c.vendor, .domain = c.domain, .partition = partition, .deploy_dir = c.deploy_dir}, name);
}

}  // namespace

void run_latency_bench(const msk::model::PatientModel& model, const ViewerBenchConfig& c) {
  const auto partition = "viewer-bench-" + std::to_string(::getpid());
  bus::Participant source(options_for(c, partition, "bench-source"));
  bus::Participant bridge_side(options_for(c, partition, "bench-bridge"));
  bus::Participant peer_side(options_for(c, partition, "bench-peer"));
  Bridge bridge(bridge_side, c.port, c.web_root);
  PeerReaders peer(peer_side);
  msk::model::ModelPublisher publisher(source);
  publisher.publish(model);
  FrameFeed feed(source, model);
  if (!feed.wait_for_readers(2, std::chrono::seconds(20)))
    throw std::runtime_error("the bridge and the peer did not match");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (bridge.scene.revision() != model.revision)
    if (std::chrono::steady_clock::now() > until)
      throw std::runtime_error("the bridge got no model");
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  msk::viewer::ViewerClient client("127.0.0.1", bridge.server.port());
  if (!client.next(std::chrono::seconds(10))) throw std::runtime_error("the client got no model");
  publish_paced(feed, c.frames, c.rate_hz, 0);
  uint64_t messages = 0, bytes = 0;
  const auto browser = browser_latencies_ms(client, messages, bytes);
  const auto bus_side = peer.latencies_ms();
  std::vector<double> added, at_browser, at_peer;
  for (const auto& [key, ms] : browser) {
    // The first frames pay for connections still settling (first samples on new endpoints).
    if (std::get<2>(key) <= warm_up_frames) continue;
    const auto it = bus_side.find(key);
    if (it == bus_side.end()) continue;
    added.push_back(ms - it->second);
    at_browser.push_back(ms);
    at_peer.push_back(it->second);
  }
  if (added.empty()) throw std::runtime_error("no item reached both the browser and the peer");
  const auto line = [&](const char* metric, double value, const char* unit) {
    JsonLine l;
    l.add("bench", "viewer").add("metric", metric).add("value", value).add("unit", unit);
    l.add("vendor", bus::to_string(c.vendor)).add("model", c.model_name).add("items", uint64_t(added.size()));
    return l;
  };
  line("bridge_added_latency_median", median(added), "ms").emit();
  line("bridge_added_latency_p99", quantile(added, 0.99), "ms").emit();
  line("browser_latency_median", median(at_browser), "ms").add("peer_bus_latency_median_ms", median(at_peer)).emit();
  line("browser_latency_p99", quantile(at_browser, 0.99), "ms")
      .add("peer_bus_latency_p99_ms", quantile(at_peer, 0.99))
      .emit();
  line("frame_messages_per_s", double(messages) * c.rate_hz / double(c.frames), "1/s")
      .add("frames_published_per_s", c.rate_hz)
      .add("mb_per_s", double(bytes) * 1e-6 * c.rate_hz / double(c.frames))
      .emit();
}

void run_serve(const msk::model::PatientModel& model, const ViewerBenchConfig& c) {
  const auto partition = "viewer-serve-" + std::to_string(::getpid());
  bus::Participant source(options_for(c, partition, "bench-source"));
  bus::Participant bridge_side(options_for(c, partition, "bench-bridge"));
  Bridge bridge(bridge_side, c.port, c.web_root);
  msk::model::ModelPublisher publisher(source);
  publisher.publish(model);
  FrameFeed feed(source, model);
  feed.wait_for_readers(1, std::chrono::seconds(20));
  log("serving %s", bridge.server.url().c_str());
  publish_paced(feed, 0, c.rate_hz, c.serve_s);
  const auto s = bridge.server.counters();
  JsonLine l;
  l.add("bench", "viewer").add("metric", "served_messages").add("value", s.messages_sent).add("unit", "messages");
  l.add("bytes", s.bytes_sent).add("browsers", s.connections).add("model", c.model_name).emit();
}

}  // namespace bench
