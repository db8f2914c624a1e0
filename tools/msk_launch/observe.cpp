// msk-launch status and wait: a running deployment seen from any host on the bus.
#include "node/status_monitor.hpp"
#include "verbs.hpp"

#include <launch/table.hpp>

#include <cli/bus_flags.hpp>
#include <deploy/deployment.hpp>
#include <runtime/run_loop.hpp>

#include <cstdio>
#include <memory>

namespace msk::launch::cli {
namespace {

struct BusChoice {
  msk::cli::BusFlags bus;
  std::string file;  ///< a deployment file: its domain, partition and default vendor config
  std::string deploy_dir;

  bus::ParticipantOptions participant() const {
    auto o = bus.participant("msk-launch");
    if (file.empty()) return o;
    const auto d = deploy::read_deployment(file, {.check_files = false, .deploy_dir_as = deploy_dir});
    if (bus.domain < 0) o.domain = d.domain;
    if (bus.partition.empty()) o.partition = d.partition;
    if (bus.security.empty() && !d.security_dir.empty())
      o.security = msk::security::files_in(d.security_dir / ("monitor-" + std::string(bus::to_string(o.vendor))));
    if (bus.config.empty())
      for (const auto& s : d.services)
        if (s.vendor == std::string(bus::to_string(o.vendor)) && !s.config.empty()) o.config_file = s.config.string();
    return o;
  }
  void add_to(CLI::App& c) {
    bus.add_to(c);
    c.add_option("file", file, "deployment file: its domain, partition and vendor config (else the bus options)");
    c.add_option("--deploy-dir", deploy_dir, "the base of the file's relative config paths (default: its folder)");
  }
};

struct StatusFlags {
  BusChoice bus;
  double listen_s = 2.5;
  bool json = false;
};

int status(const StatusFlags& f) {
  bus::Participant participant(f.bus.participant());
  StatusMonitor monitor(participant);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(f.listen_s);
  while (std::chrono::steady_clock::now() < end && !runtime::stop_requested())
    monitor.spin(std::chrono::milliseconds(100));
  const auto rows = monitor.rows();
  std::printf("%s", f.json ? format_json(rows).c_str() : format_table(rows).c_str());
  return rows.empty() ? 3 : 0;
}

struct WaitFlags {
  BusChoice bus;
  std::vector<std::string> until;
  double timeout_s = 60;
  bool json = false;
};

int wait(const WaitFlags& f) {
  std::vector<Condition> conditions;
  for (const auto& text : f.until) conditions.emplace_back(text);
  bus::Participant participant(f.bus.participant());
  StatusMonitor monitor(participant);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(f.timeout_s);
  while (!runtime::stop_requested()) {
    monitor.spin(std::chrono::milliseconds(100));
    const auto rows = monitor.rows();
    bool all = true;
    for (const auto& c : conditions) all = all && c.holds(rows);
    if (all) {
      if (f.json) std::printf("%s", format_json(rows).c_str());
      for (const auto& c : conditions) std::printf("msk-launch: holds: %s\n", c.explain(rows).c_str());
      return 0;
    }
    if (std::chrono::steady_clock::now() >= end) {
      std::fprintf(stderr, "msk-launch: wait: not all conditions held after %g s\n", f.timeout_s);
      for (const auto& c : conditions)
        std::fprintf(stderr, "msk-launch:   %s %s\n", c.holds(rows) ? "holds:" : "open: ", c.explain(rows).c_str());
      std::fprintf(stderr, "%s", format_table(rows).c_str());
      return 1;
    }
  }
  return 130;
}

}  // namespace

Verb add_status(CLI::App& app) {
  auto* c = app.add_subcommand("status", "the state of every service on the bus (a running deployment)");
  auto f = std::make_shared<StatusFlags>();
  f->bus.add_to(*c);
  c->add_option("--listen", f->listen_s, "seconds to collect status for (statuses come once a second)");
  c->add_flag("--json", f->json, "one JSON object per service and line");
  return {c, [f] { return status(*f); }};
}

Verb add_wait(CLI::App& app) {
  auto* c = app.add_subcommand("wait", "wait until conditions on the services' status hold");
  auto f = std::make_shared<WaitFlags>();
  f->bus.add_to(*c);
  c->add_option("--until", f->until,
                "a condition, e.g. 'fusion.frames_out>=240' or 'wrapping.state==ready' (repeatable; all must hold)")
      ->required();
  c->add_option("--timeout", f->timeout_s, "give up after this many seconds (exit 1, showing what did not hold)");
  c->add_flag("--json", f->json, "print the rows once the conditions hold");
  return {c, [f] { return wait(*f); }};
}

}  // namespace msk::launch::cli
