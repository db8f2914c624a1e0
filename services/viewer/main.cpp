// msk-viewer: the viewer bridge. Follows the patient model and the pipeline's per-frame topics
// on the bus and serves the muscle view to browsers: the page over HTTP, the scene over a
// WebSocket (PROTOCOL.md). Prints the page's address, then a progress line per second; bad
// input is logged to stderr and ignored.
#include <viewer_node/viewer_bridge.hpp>
#include <viewer_node/viewer_server.hpp>

#include <cli/bus_flags.hpp>
#include <cli/main_failure.hpp>
#include <process/child_process.hpp>
#include <runtime/run_loop.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

namespace {

#ifdef MSK_VIEWER_DEFAULT_WEB_ROOT
constexpr const char* build_web_root = MSK_VIEWER_DEFAULT_WEB_ROOT;
#else
constexpr const char* build_web_root = "";
#endif

// The page of an installed viewer (PREFIX/bin/msk-viewer, PREFIX/share/msk/viewer/www), else
// the build tree's.
std::string default_web_root() {
  const auto installed = std::filesystem::path(msk::process::self_executable()).parent_path().parent_path() / "share" /
                         "msk" / "viewer" / "www";
  if (std::filesystem::is_regular_file(installed / "index.html")) return installed.string();
  return build_web_root;
}

struct Options {
  msk::cli::BusFlags bus;
  msk::runtime::RunFlags run;
};

using ull = unsigned long long;

std::string progress(const msk::viewer::ViewerBridge& bridge, const msk::viewer::ViewerServer& server) {
  const auto b = bridge.counters();
  const auto s = server.counters();
  char line[320];
  std::snprintf(line, sizeof line,
                "%llu samples in, %llu refused, %llu browsers, %llu messages (%llu models) sent, %.1f MB, "
                "%llu bad browser messages, mean bus latency %.2f ms",
                ull(b.samples_in), ull(b.refused), ull(s.browsers), ull(s.messages_sent), ull(s.models_sent),
                double(s.bytes_sent) / 1e6, ull(s.bad_browser_messages), b.mean_bus_latency_s * 1e3);
  return line;
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{"msk-viewer: the pipeline in a browser (HTTP + WebSocket bridge of the bus)"};
  Options o;
  msk::viewer::ViewerBridgeOptions bo;
  msk::viewer::ServerOptions so;
  std::string web_root = default_web_root();
  o.bus.add_to(app);
  app.add_option("--model-subject", bo.model_subject, "patient model to follow (default: the first announced)");
  app.add_option("--address", so.address, "address to listen on (default loopback; 0.0.0.0 for every interface)");
  app.add_option("--port", so.port, "port to listen on (0: any free port)");
  app.add_option("--max-rate", so.max_frame_rate_hz,
                 "most frame messages a second to each browser (0: as fast as it reads; the page asks for its own)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--web-root", web_root, "folder of the page's files")->check(CLI::ExistingDirectory);
  bool no_foxglove = false;
  app.add_flag("--no-foxglove", no_foxglove,
               "do not serve Foxglove's WebSocket protocol (foxglove.websocket.v1) on the same port");
  o.run.add_to(app, "stop after taking this many samples");
  CLI11_PARSE(app, argc, argv);
  msk::runtime::install_stop_signals();
  if (web_root.empty() || !std::filesystem::is_regular_file(std::filesystem::path(web_root) / "index.html"))
    throw std::runtime_error("no page at '" + web_root +
                             "' (index.html); build the msk_viewer_web target or pass --web-root");
  so.web_root = web_root;
  const bus::ParticipantOptions po = o.bus.participant("msk-viewer");
  bus::Participant participant(po);
  msk::viewer::Scene scene;
  msk::viewer::ProblemLog problems;
  msk::viewer::ViewerBridge bridge(participant, scene, problems, bo);
  so.status = [&bridge] {
    const auto c = bridge.counters();
    return nlohmann::json{{"samples_in", c.samples_in},
                          {"refused", c.refused},
                          {"rejected_parts", c.rejected_parts},
                          {"mean_latency_ms", c.mean_bus_latency_s * 1e3}};
  };
  msk::viewer::FoxgloveChannels foxglove;
  if (!no_foxglove) bridge.feed(foxglove);
  msk::viewer::ViewerServer server(scene, problems, so, no_foxglove ? nullptr : &foxglove);
  bridge.on_change([&server] { server.notify(); });
  foxglove.on_change([&server](uint32_t channel, const std::string& key) { server.notify_foxglove(channel, key); });
  std::printf("msk-viewer: serving %s on domain %u (web root %s)%s\n", server.url().c_str(), po.domain,
              web_root.c_str(), no_foxglove ? "" : "; Foxglove: ws:// on the same port");
  std::fflush(stdout);
  uint32_t revision = 0;
  msk::runtime::run_loop("msk-viewer", o.run,
                         {.spin =
                              [&](std::chrono::milliseconds timeout) {
                                const auto n = static_cast<uint64_t>(bridge.spin_once(timeout));
                                for (const auto& line : problems.take())
                                  std::fprintf(stderr, "msk-viewer: %s\n", line.c_str());
                                if (scene.revision() != revision) {
                                  revision = scene.revision();
                                  std::printf("msk-viewer: following model revision %u\n", revision);
                                }
                                return n;
                              },
                          .progress = [&] { return progress(bridge, server); },
                          .status = &bridge.status()});
  std::printf("msk-viewer: done: %s\n", progress(bridge, server).c_str());
  return 0;
} catch (const std::exception& e) {
  return msk::cli::report_failure("msk-viewer", e);
}
