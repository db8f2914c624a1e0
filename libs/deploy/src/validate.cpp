#include "located.hpp"

#include <deploy/programs.hpp>

#include <arpa/inet.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <regex>
#include <set>

namespace msk::deploy::detail {

using google::protobuf::Message;
using google::protobuf::TextFormat;

int line_of(const TextFormat::ParseInfoTree* tree, const Message& message, const std::string& name, int index,
            int fallback) {
  const auto* field = message.GetDescriptor()->FindFieldByName(name);
  if (!tree || !field) return fallback;
  auto at = tree->GetLocation(field, field->is_repeated() ? index : -1);
  // A list (`args: [a, b]`) is recorded once, where the field's name is.
  if (at.line < 0 && field->is_repeated() && index > 0) at = tree->GetLocation(field, 0);
  return at.line >= 0 ? at.line + 1 : fallback;
}

const TextFormat::ParseInfoTree* nested(const TextFormat::ParseInfoTree* tree, const Message& message,
                                        const std::string& name, int index) {
  const auto* field = message.GetDescriptor()->FindFieldByName(name);
  return tree && field ? tree->GetTreeForNested(field, field->is_repeated() ? index : -1) : nullptr;
}

namespace {

// Names become unit file names, environment values and status keys: keep them plain.
bool plain_name(const std::string& s) {
  static const std::regex re("[A-Za-z0-9][A-Za-z0-9_.-]{0,62}");
  return std::regex_match(s, re);
}

bool ip_address(const std::string& s) {
  unsigned char buf[16];
  return inet_pton(AF_INET, s.c_str(), buf) == 1 || inet_pton(AF_INET6, s.c_str(), buf) == 1;
}

// Options the launcher sets from the deployment itself.
const std::set<std::string>& reserved_flags() {
  static const std::set<std::string> flags{"--vendor", "--domain", "--config", "--partition", "--port", "--security"};
  return flags;
}

class Validator {
 public:
  Validator(const proto::Deployment& d, const TextFormat::ParseInfoTree& tree, const std::filesystem::path& file,
            const ReadOptions& options)
      : d_(d),
        tree_(tree),
        file_(file),
        folder_(options.deploy_dir_as.empty() ? file.parent_path() : options.deploy_dir_as),
        options_(options) {
    data_root_ = options.data_root;
    if (data_root_.empty()) {
      const char* env = std::getenv("MSK_DATA_ROOT");
      data_root_ = env && *env ? std::filesystem::path(env) : folder_ / ".." / ".." / "shared" / "data";
    }
  }

  Deployment run() {
    Deployment out{.name = d_.name().empty() ? file_.stem().string() : d_.name(),
                   .domain = d_.domain(),
                   .partition = d_.partition(),
                   .stream_mode = d_.bus().stream_mode(),
                   .file = file_};
    if (d_.domain() > 232) fail(line("domain"), "domain " + std::to_string(d_.domain()) + " is out of range 0..232");
    check_vendor(d_.bus().vendor(), line_in(nested(&tree_, d_, "bus", 0), d_.bus(), "vendor"));
    if (const auto& m = d_.bus().stream_mode(); !m.empty() && m != "live" && m != "lossless")
      fail(line_in(nested(&tree_, d_, "bus", 0), d_.bus(), "stream_mode"),
           "unknown stream_mode '" + m + "' (live or lossless)");
    if (d_.has_security()) {
      if (d_.security().dir().empty()) fail(line("security"), "security { dir } is empty");
      out.security_dir = (folder_ / d_.security().dir()).lexically_normal();
    }
    hosts(out);
    std::vector<ServiceSpec> services;
    std::vector<int> declared;  // per process: the index of the service block it came from
    std::map<std::string, std::vector<std::string>> instances;  // declared name -> process names
    for (int i = 0; i < d_.service_size(); ++i)
      for (auto& spec : replicate(i, service(i, out), out)) {
        instances[d_.service(i).name()].push_back(spec.name);
        services.push_back(std::move(spec));
        declared.push_back(i);
      }
    if (services.empty()) fail(0, "no service");
    unique_names(services);
    if (!out.security_dir.empty()) reserved_identities(services, declared);
    for (auto& spec : services) {
      std::vector<std::string> after;
      for (const auto& dep : spec.after) after.insert(after.end(), instances[dep].begin(), instances[dep].end());
      spec.after = std::move(after);
    }
    ports(services, declared);
    out.services = start_order(std::move(services));
    return out;
  }

 private:
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw DeploymentError(file_.string(), line, message);
  }
  int line(const std::string& field, int index = -1) const { return line_of(&tree_, d_, field, index, 0); }
  static int line_in(const TextFormat::ParseInfoTree* t, const Message& m, const std::string& field, int index = -1,
                     int fallback = 0) {
    return line_of(t, m, field, index, fallback);
  }

  void check_vendor(const std::string& vendor, int at) const {
    if (!vendor.empty() && vendor != "cyclone" && vendor != "fastdds")
      fail(at, "unknown vendor '" + vendor + "' (cyclone or fastdds)");
  }

  void hosts(Deployment& out) const {
    for (int i = 0; i < d_.host_size(); ++i) {
      const auto& h = d_.host(i);
      const auto* t = nested(&tree_, d_, "host", i);
      const int at = line("host", i);
      if (!plain_name(h.name()))
        fail(line_in(t, h, "name", -1, at), "host name '" + h.name() + "' is not a plain name");
      if (out.find_host(h.name())) fail(at, "host '" + h.name() + "' is declared twice");
      if (!h.address().empty() && !ip_address(h.address()))
        fail(line_in(t, h, "address", -1, at), "host '" + h.name() + "': '" + h.address() + "' is not an IP address");
      if (!h.netns().empty() && !plain_name(h.netns()))
        fail(line_in(t, h, "netns", -1, at), "host '" + h.name() + "': netns '" + h.netns() + "' is not a plain name");
      out.hosts.push_back({.name = h.name(), .address = h.address(), .netns = h.netns(), .line = at});
    }
    if (out.hosts.empty()) out.hosts.push_back({.name = "localhost"});
  }

  ServiceSpec service(int i, const Deployment& out) const {
    const auto& s = d_.service(i);
    const auto* t = nested(&tree_, d_, "service", i);
    const int at = line("service", i);
    auto field = [&](const std::string& name, int index = -1) { return line_in(t, s, name, index, at); };
    ServiceSpec spec{.name = s.name(), .program = s.program(), .line = at};
    if (!plain_name(s.name())) fail(field("name"), "service name '" + s.name() + "' is not a plain name");
    for (int k = 0; k < i; ++k)
      if (d_.service(k).name() == s.name()) fail(at, "service '" + s.name() + "' is declared twice");
    const Program* program = find_program(s.program());
    if (!program) fail(field("program"), "service '" + s.name() + "': unknown program '" + s.program() + "'" + known());
    spec.host = s.host();
    if (spec.host.empty() && s.replicas().hosts_size() > 0) {
      spec.host = s.replicas().hosts(0);  // each shard's host is checked with the replicas
    } else if (spec.host.empty()) {
      if (out.hosts.size() != 1) fail(at, "service '" + s.name() + "' names no host (the deployment has several)");
      spec.host = out.hosts.front().name;
    } else if (!out.find_host(spec.host)) {
      fail(field("host"), "service '" + s.name() + "': unknown host '" + spec.host + "'");
    }
    spec.vendor = !s.vendor().empty() ? s.vendor() : !d_.bus().vendor().empty() ? d_.bus().vendor() : "cyclone";
    check_vendor(s.vendor(), field("vendor"));
    config(s, spec, field("config"));
    for (int k = 0; k < s.after_size(); ++k) {
      const auto& dep = s.after(k);
      if (dep == s.name()) fail(field("after", k), "service '" + s.name() + "' waits for itself");
      bool known_dep = false;
      for (const auto& other : d_.service()) known_dep = known_dep || other.name() == dep;
      if (!known_dep) fail(field("after", k), "service '" + s.name() + "' waits for unknown service '" + dep + "'");
      spec.after.push_back(dep);
    }
    restart(s, t, spec, at);
    for (int k = 0; k < s.env_size(); ++k) spec.env.push_back(env(s.env(k), s.name(), field("env", k)));
    spec.port = s.port();
    if (spec.port > 65535)
      fail(field("port"), "service '" + s.name() + "': port " + std::to_string(spec.port) + " is out of range");
    if (spec.port && !program->takes_port)
      fail(field("port"), "service '" + s.name() + "': " + s.program() + " listens on no port");
    spec.finite = s.finite();
    if (s.ready_timeout_s() < 0) fail(field("ready_timeout_s"), "service '" + s.name() + "': negative ready timeout");
    if (s.ready_timeout_s() > 0) spec.ready_timeout_s = s.ready_timeout_s();
    for (int k = 0; k < s.args_size(); ++k) spec.args.push_back(argument(s.args(k), s.name(), field("args", k)));
    if (spec.port) spec.args.insert(spec.args.end(), {"--port", std::to_string(spec.port)});
    return spec;
  }

  // The processes of service i (spec, as service() read it): its shards and their standbys;
  // spec alone without `replicas`.
  std::vector<ServiceSpec> replicate(int i, ServiceSpec spec, Deployment& out) const {
    const auto& s = d_.service(i);
    if (!s.has_replicas()) return {std::move(spec)};
    const auto& r = s.replicas();
    const auto* t = nested(&tree_, d_, "service", i);
    const auto* rt = nested(t, s, "replicas", 0);
    const int where = line_in(t, s, "replicas", -1, spec.line);
    const std::string who = "service '" + s.name() + "'";
    const Program& program = *find_program(spec.program);
    if (r.shards() > 64)
      fail(line_in(rt, r, "shards", -1, where),
           who + ": replicas.shards is " + std::to_string(r.shards()) + ", not 2..64");
    const uint32_t shards = std::max(1u, r.shards());
    if (shards == 1 && r.standby_hosts_size() == 0)
      fail(where, who + ": replicas has neither shards (2..64) nor standby_hosts");
    if (shards > 1 && !program.per_muscle)
      fail(where, who + ": " + spec.program + " takes no share of the muscles (msk-wrapping and msk-fibres do)");
    if (r.standby_hosts_size() > 0 && !program.failover)
      fail(line_in(rt, r, "standby_hosts", 0, where),
           who + ": " + spec.program + " has no hot standby (msk-fusion, msk-wrapping and msk-fibres do)");
    for (int k = 0; k < s.args_size(); ++k) {
      const auto flag = s.args(k).substr(0, s.args(k).find('='));
      if ((shards > 1 && (flag == "--shard" || flag == "--muscles")) ||
          (r.standby_hosts_size() > 0 && (flag == "--failover-group" || flag == "--ownership-strength" ||
                                          flag == "--stream-lease-ms" || flag == "--stream-ownership")))
        fail(line_in(t, s, "args", k, spec.line), who + ": " + flag + " is set from replicas");
    }
    auto check_hosts = [&](const std::string& field, int count, auto host) {
      for (int k = 0; k < count; ++k)
        if (!out.find_host(host(k)))
          fail(line_in(rt, r, field, k, where), who + ": unknown host '" + host(k) + "' in replicas");
    };
    check_hosts("hosts", r.hosts_size(), [&](int k) { return r.hosts(k); });
    check_hosts("standby_hosts", r.standby_hosts_size(), [&](int k) { return r.standby_hosts(k); });
    const uint32_t lease_ms = r.lease_ms() > 0 ? r.lease_ms() : 300;
    const int standbys = r.standby_hosts_size();
    if (standbys > 0) out.exclusive_streams = true;
    std::vector<ServiceSpec> processes;
    auto add = [&](ServiceSpec p, const std::string& name) {
      p.name = name;
      if (!plain_name(p.name))
        fail(line_in(t, s, "name", -1, spec.line), who + ": process name '" + p.name + "' is too long");
      processes.push_back(std::move(p));
    };
    for (uint32_t n = 1; n <= shards; ++n) {
      ServiceSpec primary = spec;
      const std::string group = shards > 1 ? spec.name + "-" + std::to_string(n) : spec.name;
      if (r.hosts_size() > 0) {
        primary.host = r.hosts(static_cast<int>((n - 1) % static_cast<uint32_t>(r.hosts_size())));
        config(s, primary, where);
      }
      if (shards > 1)
        primary.args.insert(primary.args.end(), {"--shard", std::to_string(n) + "/" + std::to_string(shards)});
      if (standbys > 0)
        primary.env.insert(primary.env.end(),
                           {"MSK_FAILOVER_GROUP=" + group, "MSK_STREAM_LEASE_MS=" + std::to_string(lease_ms),
                            "MSK_OWNERSHIP_STRENGTH=" + std::to_string(standbys + 1)});
      for (int k = 1; k <= standbys; ++k) {
        ServiceSpec standby = primary;
        standby.host = r.standby_hosts(k - 1);
        config(s, standby, where);
        standby.env.back() = "MSK_OWNERSHIP_STRENGTH=" + std::to_string(standbys + 1 - k);
        add(std::move(standby), group + "-standby" + (standbys > 1 ? std::to_string(k) : ""));
      }
      add(std::move(primary), group);
    }
    // The primary of each group first in the list (the standbys were added before it).
    std::stable_partition(processes.begin(), processes.end(),
                          [](const ServiceSpec& p) { return p.name.find("-standby") == std::string::npos; });
    return processes;
  }

  void unique_names(const std::vector<ServiceSpec>& services) const {
    std::set<std::string> seen;
    for (const auto& spec : services)
      if (!seen.insert(spec.name).second)
        fail(spec.line,
             "service '" + spec.name + "' is declared twice (a shard of a replicated service has that name)");
  }

  void config(const proto::Service& s, ServiceSpec& spec, int at) const {
    std::string given = s.config();
    int where = at;
    if (given.empty()) {
      const auto* bt = nested(&tree_, d_, "bus", 0);
      const bool cyclone = spec.vendor == "cyclone";
      given = cyclone ? d_.bus().cyclone_config() : d_.bus().fastdds_config();
      where = line_in(bt, d_.bus(), cyclone ? "cyclone_config" : "fastdds_config", -1, line("bus"));
    }
    if (given.empty()) return;
    // One entry for the services of every host: each process gets its own host's config.
    for (auto at = given.find("${host}"); at != std::string::npos; at = given.find("${host}"))
      given.replace(at, 7, spec.host);
    const std::filesystem::path p =
        std::filesystem::path(given).is_absolute() ? std::filesystem::path(given) : folder_ / given;
    spec.config = p.lexically_normal();
    if (options_.check_files && !std::filesystem::is_regular_file(spec.config))
      fail(where, "service '" + s.name() + "': no vendor config at '" + spec.config.string() + "'");
  }

  void restart(const proto::Service& s, const TextFormat::ParseInfoTree* t, ServiceSpec& spec, int at) const {
    const auto& r = s.restart();
    const auto* rt = nested(t, s, "restart", 0);
    const int where = line_in(t, s, "restart", -1, at);
    auto& p = spec.restart;
    p.kind = r.policy() == proto::Restart::ON_FAILURE ? RestartPolicy::Kind::on_failure
             : r.policy() == proto::Restart::ALWAYS   ? RestartPolicy::Kind::always
                                                      : RestartPolicy::Kind::never;
    p.max_restarts = r.max_restarts();
    if (r.backoff_s() < 0 || r.max_backoff_s() < 0)
      fail(line_in(rt, r, r.backoff_s() < 0 ? "backoff_s" : "max_backoff_s", -1, where),
           "service '" + s.name() + "': negative backoff");
    if (r.backoff_s() > 0) p.backoff_s = r.backoff_s();
    if (r.max_backoff_s() > 0) p.max_backoff_s = r.max_backoff_s();
    if (p.max_backoff_s < p.backoff_s)
      fail(line_in(rt, r, "max_backoff_s", -1, where), "service '" + s.name() + "': max_backoff_s below backoff_s");
  }

  std::string env(const std::string& entry, const std::string& service, int at) const {
    static const std::regex re("[A-Za-z_][A-Za-z0-9_]*=.*");
    if (!std::regex_match(entry, re)) fail(at, "service '" + service + "': env '" + entry + "' is not NAME=value");
    const auto name = entry.substr(0, entry.find('='));
    if (name == "MSK_SERVICE_NAME" || name == "MSK_HOST_NAME")
      fail(at, "service '" + service + "': " + name + " is set by the launcher");
    return entry;
  }

  // The tools' identities and the CAs live beside the services' in the security folder.
  void reserved_identities(const std::vector<ServiceSpec>& services, const std::vector<int>& declared) const {
    static const std::set<std::string> reserved{"ca", "launcher-cyclone", "launcher-fastdds", "monitor-cyclone",
                                                "monitor-fastdds"};
    for (size_t i = 0; i < services.size(); ++i)
      if (reserved.count(services[i].name))
        fail(line("service", declared[i]), "service name '" + services[i].name +
                                               "' is the name of a tool identity or the CA folder in a secured deployment");
  }

  std::string argument(const std::string& arg, const std::string& service, int at) const {
    const auto flag = arg.substr(0, arg.find('='));
    if (reserved_flags().count(flag))
      fail(at, "service '" + service + "': " + flag +
                   " is set from the deployment (vendor, domain, config, partition, port, security)");
    std::string out;
    for (size_t pos = 0; pos < arg.size();) {
      const auto open = arg.find("${", pos);
      if (open == std::string::npos) {
        out += arg.substr(pos);
        break;
      }
      const auto close = arg.find('}', open);
      if (close == std::string::npos) fail(at, "service '" + service + "': unclosed ${ in '" + arg + "'");
      const auto name = arg.substr(open + 2, close - open - 2);
      out += arg.substr(pos, open - pos);
      if (name == "deploy")
        out += folder_.string();
      else if (name == "data")
        out += data_root_.string();
      else
        fail(at, "service '" + service + "': unknown variable ${" + name + "} (${deploy} or ${data})");
      pos = close + 1;
    }
    return out;
  }

  // declared[k]: the service block process k came from (replicas make several of one).
  void ports(const std::vector<ServiceSpec>& services, const std::vector<int>& declared) const {
    std::map<std::pair<std::string, uint32_t>, std::string> taken;
    for (size_t k = 0; k < services.size(); ++k) {
      const auto& s = services[k];
      if (!s.port) continue;
      const auto [it, fresh] = taken.emplace(std::make_pair(s.host, s.port), s.name);
      if (!fresh)
        fail(line_in(nested(&tree_, d_, "service", declared[k]), d_.service(declared[k]), "port", -1, s.line),
             "services '" + it->second + "' and '" + s.name + "' both listen on port " + std::to_string(s.port) +
                 " of host '" + s.host + "'");
    }
  }

  // Kahn's order, stable in file order; a cycle is named service by service.
  std::vector<ServiceSpec> start_order(std::vector<ServiceSpec> services) const {
    std::vector<ServiceSpec> order;
    std::set<std::string> started;
    std::vector<bool> done(services.size(), false);
    while (order.size() < services.size()) {
      bool progressed = false;
      for (size_t k = 0; k < services.size(); ++k) {
        if (done[k]) continue;
        const auto& deps = services[k].after;
        if (!std::all_of(deps.begin(), deps.end(), [&](const auto& d) { return started.count(d) > 0; })) continue;
        done[k] = true, progressed = true;
        started.insert(services[k].name);
        order.push_back(services[k]);
      }
      if (!progressed) fail_cycle(services, done);
    }
    return order;
  }

  [[noreturn]] void fail_cycle(const std::vector<ServiceSpec>& services, const std::vector<bool>& done) const {
    std::map<std::string, const ServiceSpec*> left;
    for (size_t k = 0; k < services.size(); ++k)
      if (!done[k]) left[services[k].name] = &services[k];
    // Follow unmet dependencies from the first service left until one repeats.
    const ServiceSpec* s = nullptr;
    for (size_t k = 0; k < services.size() && !s; ++k)
      if (!done[k]) s = &services[k];
    std::vector<std::string> path;
    std::set<std::string> seen;
    while (s && !seen.count(s->name)) {
      seen.insert(s->name), path.push_back(s->name);
      const ServiceSpec* next = nullptr;
      for (const auto& d : s->after)
        if (left.count(d)) next = left[d];
      s = next;
    }
    std::string text;
    const auto from = std::find(path.begin(), path.end(), s ? s->name : path.front());
    for (auto it = from; it != path.end(); ++it) text += *it + " -> ";
    text += s ? s->name : path.front();
    fail(left[*from]->line, "the dependencies form a cycle: " + text);
  }

  static std::string known() {
    std::string names;
    for (const auto& p : programs()) names += (names.empty() ? "" : ", ") + p.name;
    return " (one of " + names + ")";
  }

  const proto::Deployment& d_;
  const TextFormat::ParseInfoTree& tree_;
  std::filesystem::path file_, folder_, data_root_;
  ReadOptions options_;
};

}  // namespace

Deployment validate(const proto::Deployment& d, const TextFormat::ParseInfoTree& tree,
                    const std::filesystem::path& file, const ReadOptions& options) {
  return Validator(d, tree, file, options).run();
}

}  // namespace msk::deploy::detail
