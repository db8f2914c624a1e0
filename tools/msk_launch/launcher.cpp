#include "launcher.hpp"

#include "verbs.hpp"

#include <launch/table.hpp>

#include <runtime/run_loop.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <thread>

namespace msk::launch::cli {
namespace {

// The launcher joins as a Cyclone participant unless every service is on Fast DDS (it reads
// and writes status only, and both vendors interoperate), with the vendor config of one of
// its host's services (a host's config names the host's own address).
std::optional<bus::ParticipantOptions> bus_options(const deploy::Deployment& d, const std::string& host) {
  std::vector<const deploy::ServiceSpec*> candidates;
  if (!host.empty()) candidates = d.services_on(host);
  if (host.empty())
    for (const auto& s : d.services)
      if (d.find_host(s.host)->netns.empty()) candidates.push_back(&s);
  // Every service inside a namespace: this launcher supervises their hosts' launchers only,
  // and joins no bus (it would have no address of theirs to join it on).
  if (candidates.empty()) return std::nullopt;
  std::string vendor = "fastdds", config;
  for (const auto* s : candidates)
    if (s->vendor == "cyclone") vendor = "cyclone";
  for (const auto* s : candidates)
    if (s->vendor == vendor && !s->config.empty()) config = s->config.string();
  bus::ParticipantOptions o{.vendor = bus::parse_vendor(vendor),
                            .domain = d.domain,
                            .name = "msk-launch",
                            .config_file = config,
                            .partition = d.partition};
  if (!d.security_dir.empty()) o.security = msk::security::files_in(d.security_dir / ("launcher-" + vendor));
  return o;
}

}  // namespace

Launcher::Launcher(const deploy::Deployment& deployment, LaunchOptions options)
    : deployment_(deployment), options_(std::move(options)) {
  if (!options_.host.empty() && !deployment_.find_host(options_.host))
    throw std::invalid_argument("no host '" + options_.host + "' in " + deployment_.file.string());
  if (options_.log_dir.empty()) options_.log_dir = deployment_.name + "-logs";
  std::vector<const deploy::ServiceSpec*> mine;
  if (!options_.host.empty()) {
    mine = deployment_.services_on(options_.host);
  } else {
    launchers_.reserve(deployment_.hosts.size());
    for (const auto& h : deployment_.hosts) {
      if (h.netns.empty()) continue;
      if (deployment_.services_on(h.name).empty()) continue;
      launchers_.push_back(namespace_launcher(h));
    }
    for (const auto& s : deployment_.services)
      if (deployment_.find_host(s.host)->netns.empty()) mine.push_back(&s);
    for (const auto& l : launchers_) mine.push_back(&l);
  }
  if (mine.empty()) throw std::invalid_argument("no service to run on host '" + options_.host + "'");
  std::filesystem::create_directories(options_.log_dir);
  // Each service's frame file (runtime::LastFrameFile): kept across its restarts, so a
  // restarted process counts what it missed; none left from an earlier run.
  std::filesystem::create_directories(state_dir());
  for (const auto* s : mine) std::filesystem::remove(state_dir() / (s->name + ".frame"));
  if (const auto bus = bus_options(deployment_, options_.host)) {
    participant_ = std::make_unique<bus::Participant>(*bus);
    monitor_ = std::make_unique<StatusMonitor>(*participant_);
    writer_ = std::make_unique<LaunchStatusWriter>(*participant_, deployment_.name);
  }
  supervisor_ = std::make_unique<Supervisor>(mine);
  children_.resize(mine.size());
}

deploy::ServiceSpec Launcher::namespace_launcher(const deploy::HostSpec& host) const {
  deploy::ServiceSpec s{.name = "launch@" + host.name, .program = "msk-launch", .host = host.name};
  s.args = {"netns",         "exec",
            host.netns,      process::self_executable(),
            "run",           deployment_.file.string(),
            "--host",        host.name,
            "--quiet",       "--log-dir",
            options_.log_dir};
  if (!options_.bin_dir.empty()) s.args.insert(s.args.end(), {"--bin-dir", options_.bin_dir});
  // Never restarted: it ends (exit 1) when its host's services have ended and one failed, and
  // a new one would start them again whatever their own policies say. Its services die with it.
  s.restart = {.kind = deploy::RestartPolicy::Kind::never};
  return s;
}

void Launcher::start(size_t i) {
  const auto& s = *supervisor_->services()[i].spec;
  const bool stand_in = s.name.starts_with("launch@");
  process::ChildSpec spec{.out = process::ChildStdout::log_file,
                          .log_file = (std::filesystem::path(options_.log_dir) / (s.name + ".log")).string(),
                          .own_process_group = true};
  if (stand_in) {
    spec.program = "ip";
    spec.args = s.args;
  } else {
    spec.program = find_program_path(s.program, options_.bin_dir);
    if (spec.program.empty()) return supervisor_->start_failed(i, "program '" + s.program + "' not found");
    spec.args = s.args;
    spec.env = deploy::service_environment(deployment_, s);
    spec.env.push_back("MSK_STATE_DIR=" + state_dir().string());
  }
  try {
    children_[i].emplace(spec);
    supervisor_->started(i, children_[i]->pid());
    if (stand_in) supervisor_->became_up(i);  // its own services report themselves
  } catch (const std::exception& e) {
    supervisor_->start_failed(i, e.what());
  }
}

void Launcher::reap() {
  for (size_t i = 0; i < children_.size(); ++i) {
    if (!children_[i]) continue;
    if (const auto code = children_[i]->wait(std::chrono::milliseconds(0))) {
      children_[i].reset();
      supervisor_->exited(i, *code);
    }
  }
}

void Launcher::observe() {
  if (!monitor_) return;
  const auto& services = supervisor_->services();
  for (size_t i = 0; i < services.size(); ++i) {
    const auto& s = services[i];
    if (s.state != ProcessState::starting) continue;
    const auto* st = monitor_->status(s.spec->name, s.spec->host);
    if (st && st->pid == s.pid && is_up(*st)) supervisor_->became_up(i);
  }
}

void Launcher::act(const std::vector<Decision>& decisions) {
  for (const auto& d : decisions) {
    if (d.kind == Decision::Kind::start) {
      start(d.service);
    } else if (children_[d.service]) {
      std::fprintf(stderr, "msk-launch: stopping %s: %s\n", supervisor_->services()[d.service].spec->name.c_str(),
                   d.reason.c_str());
      supervisor_->timed_out(d.service);
      const int code = children_[d.service]->terminate(std::chrono::seconds(5));
      children_[d.service].reset();
      supervisor_->exited(d.service, code);
    }
  }
}

void Launcher::report(bool force) {
  if (writer_) writer_->update(*supervisor_);
  const auto rows = supervised_rows(*supervisor_, monitor_.get());
  if (!options_.quiet && isatty(STDOUT_FILENO)) {
    if (!force && std::chrono::steady_clock::now() - last_table_ < std::chrono::seconds(1)) return;
    last_table_ = std::chrono::steady_clock::now();
    std::printf("\x1b[H\x1b[2Jmsk-launch: deployment '%s', domain %u\n%s", deployment_.name.c_str(), deployment_.domain,
                format_table(rows).c_str());
    std::fflush(stdout);
    return;
  }
  // Not a terminal: one line per change of a service's supervised state.
  last_lines_.resize(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    std::string line =
        r.process + (r.pid ? " (pid " + std::to_string(r.pid) + ")" : "") + ": " + supervisor_->services()[i].message;
    if (line == last_lines_[i]) continue;
    last_lines_[i] = line;
    std::printf("msk-launch: %s [%s] %s\n", r.service.c_str(), r.host.c_str(), line.c_str());
  }
  std::fflush(stdout);
}

void Launcher::stop_everything() {
  for (const size_t i : supervisor_->stop_all()) {
    if (!children_[i]) continue;
    const int code = children_[i]->terminate(std::chrono::seconds(10));
    children_[i].reset();
    supervisor_->exited(i, code);
    report(false);  // each stop as it happens, in stop order
  }
  if (writer_) writer_->update(*supervisor_);
}

int Launcher::run() {
  const auto start = std::chrono::steady_clock::now();
  std::printf("msk-launch: running deployment '%s' (%s), domain %u, logs in %s\n", deployment_.name.c_str(),
              deployment_.file.c_str(), deployment_.domain, options_.log_dir.c_str());
  std::fflush(stdout);
  const auto up_elsewhere = [this](const std::string& name) { return monitor_ && monitor_->up(name); };
  while (!runtime::stop_requested()) {
    if (monitor_)
      monitor_->spin(std::chrono::milliseconds(50));
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    reap();
    observe();
    act(supervisor_->decide(up_elsewhere));
    report(false);
    if (supervisor_->finished()) break;
    if (options_.seconds > 0 &&
        std::chrono::steady_clock::now() - start > std::chrono::duration<double>(options_.seconds))
      break;
  }
  stop_everything();
  report(true);
  const auto failed = supervisor_->failed();
  if (failed.empty()) {
    std::printf("msk-launch: deployment '%s' stopped\n", deployment_.name.c_str());
    return 0;
  }
  std::string names;
  for (const auto& n : failed) names += (names.empty() ? "" : ", ") + n;
  std::fprintf(stderr, "msk-launch: failed: %s\n", names.c_str());
  return 1;
}

}  // namespace msk::launch::cli
