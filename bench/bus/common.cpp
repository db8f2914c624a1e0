#include "common.hpp"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <ctime>

namespace bench {
namespace {

/// When the process started (near enough: static initialisation), for log time stamps.
const auto g_start = std::chrono::steady_clock::now();

/// The signals a child role treats as "stop now".
sigset_t stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGINT);
  return set;
}

}  // namespace

std::string loopback_config(const std::string& deploy_dir, bus::Vendor vendor) {
  return deploy_dir + (vendor == bus::Vendor::cyclone ? "/cyclonedds/loopback.xml" : "/fastdds/loopback.xml");
}

bus::ParticipantOptions participant_options(const Endpoint& endpoint, const std::string& name) {
  bus::ParticipantOptions o{.vendor = endpoint.vendor,
                            .domain = endpoint.domain,
                            .name = name,
                            .config_file = loopback_config(endpoint.deploy_dir, endpoint.vendor),
                            .partition = endpoint.partition};
  if (!endpoint.security.empty()) o.security = msk::security::files_in(endpoint.security);
  return o;
}

std::vector<std::string> endpoint_args(const Endpoint& endpoint) {
  std::vector<std::string> args{"--vendor",    std::string(bus::to_string(endpoint.vendor)),
                                "--domain",    std::to_string(endpoint.domain),
                                "--partition", endpoint.partition,
                                "--deploy-dir", endpoint.deploy_dir};
  // Only the bus bench's roles take --security; the other benches' children never are secured.
  if (!endpoint.security.empty()) args.insert(args.end(), {"--security", endpoint.security});
  return args;
}

void log(const char* format, ...) {
  char text[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - g_start).count();
  std::fprintf(stderr, "msk-bench-bus[%d] %6.2f s: %s\n", static_cast<int>(getpid()), t, text);
}

void block_stop_signals() {
  const sigset_t set = stop_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

bool stop_requested(std::chrono::milliseconds wait) {
  static bool stopped = false;  // a consumed signal keeps counting: stopping is for good
  if (stopped) return true;
  const sigset_t set = stop_signals();
  timespec ts{static_cast<time_t>(wait.count() / 1000), static_cast<long>(wait.count() % 1000) * 1'000'000L};
  int rc;
  do rc = sigtimedwait(&set, nullptr, &ts);
  while (rc < 0 && errno == EINTR);
  stopped = rc > 0;
  return stopped;
}

std::filesystem::path default_data_root(const std::filesystem::path& repo) {
  const char* env = std::getenv("MSK_DATA_ROOT");
  return env != nullptr && *env != '\0' ? std::filesystem::path(env) : repo / ".." / "shared" / "data";
}

}  // namespace bench
