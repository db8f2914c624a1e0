// msk-launch check and export: the deployment file alone, no bus.
#include "verbs.hpp"

#include <deploy/deployment.hpp>
#include <deploy/systemd.hpp>
#include <process/child_process.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

namespace msk::launch::cli {
namespace {

struct CheckFlags {
  std::string file, data_root, bin_dir, deploy_dir;
  bool no_files = false;
};

int check(const CheckFlags& f) {
  try {
    const auto d = deploy::read_deployment(
        f.file, {.data_root = f.data_root, .check_files = !f.no_files, .deploy_dir_as = f.deploy_dir});
    std::set<std::string> hosts;
    for (const auto& s : d.services) hosts.insert(s.host);
    std::string order;
    for (const auto& s : d.services) order += (order.empty() ? "" : ", ") + s.name;
    if (!f.no_files)
      for (const auto& s : d.services)
        if (find_program_path(s.program, f.bin_dir).empty())
          throw deploy::DeploymentError(d.file.string(), s.line,
                                        "service '" + s.name + "': program '" + s.program + "' is not installed here");
    std::printf("msk-launch: %s: deployment '%s' is valid: %zu services on %zu hosts, domain %u; start order: %s\n",
                f.file.c_str(), d.name.c_str(), d.services.size(), hosts.size(), d.domain, order.c_str());
    return 0;
  } catch (const deploy::DeploymentError& e) {
    std::fprintf(stderr, "msk-launch: %s\n", e.what());
    return 1;
  }
}

struct ExportFlags {
  std::string kind, file, host, prefix, out, data_root;
};

int export_units(const ExportFlags& f) {
  if (f.kind != "systemd") throw std::invalid_argument("export: unknown kind '" + f.kind + "' (systemd)");
  const auto prefix = std::filesystem::absolute(f.prefix);
  const auto d = deploy::read_deployment(
      f.file, {.data_root = f.data_root, .check_files = false, .deploy_dir_as = prefix / "share" / "msk" / "deploy"});
  const auto units = deploy::systemd_units(d, {.host = f.host, .prefix = prefix});
  std::filesystem::create_directories(f.out);
  for (const auto& u : units) {
    const auto path = std::filesystem::path(f.out) / u.name;
    std::ofstream out(path, std::ios::binary);
    out << u.text;
    if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
    std::printf("msk-launch: wrote %s\n", path.c_str());
  }
  return 0;
}

}  // namespace

std::string find_program_path(const std::string& program, const std::string& bin_dir) {
  std::vector<std::filesystem::path> dirs;
  if (!bin_dir.empty()) dirs.emplace_back(bin_dir);
  if (const char* env = std::getenv("MSK_BIN_DIR"); env && *env) dirs.emplace_back(env);
  dirs.push_back(std::filesystem::path(process::self_executable()).parent_path());
#ifdef MSK_BUILD_BIN_DIR
  dirs.emplace_back(MSK_BUILD_BIN_DIR);
#endif
  for (const auto& d : dirs)
    if (auto found = process::find_program((d / program).string())) return *found;
  return process::find_program(program).value_or("");
}

Verb add_check(CLI::App& app) {
  auto* c = app.add_subcommand("check", "validate a deployment file (every fault with its line)");
  auto f = std::make_shared<CheckFlags>();
  c->add_option("file", f->file, "deployment file (.textproto)")->required();
  c->add_option("--data-root", f->data_root,
                "${data} (default $MSK_DATA_ROOT, else ../shared/data beside the checkout)");
  c->add_option("--bin-dir", f->bin_dir, "where the programs are (default: beside msk-launch, then PATH)");
  c->add_option("--deploy-dir", f->deploy_dir, "${deploy} and the base of relative config paths (default: its folder)");
  c->add_flag("--no-files", f->no_files, "do not look for config files and programs (a file for another machine)");
  return {c, [f] { return check(*f); }};
}

Verb add_export(CLI::App& app) {
  auto* c = app.add_subcommand("export", "export a host's services (systemd units)");
  auto f = std::make_shared<ExportFlags>();
  c->add_option("kind", f->kind, "systemd")->required();
  c->add_option("file", f->file, "deployment file (.textproto)")->required();
  c->add_option("--host", f->host, "the host whose services are exported")->required();
  c->add_option("--prefix", f->prefix, "where the product is installed on that host (programs in PREFIX/bin)")
      ->required();
  c->add_option("--out", f->out, "folder the unit files are written to")->required();
  c->add_option("--data-root", f->data_root, "${data} on that host");
  return {c, [f] { return export_units(*f); }};
}

}  // namespace msk::launch::cli
