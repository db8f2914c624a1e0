// msk-launch run: starts a host's services in dependency order, supervises them and stops
// them in reverse order.
#include "launcher.hpp"
#include "verbs.hpp"

#include <deploy/deployment.hpp>

#include <memory>

namespace msk::launch::cli {

Verb add_run(CLI::App& app) {
  auto* c = app.add_subcommand("run", "run and supervise a deployment's services until Ctrl-C or SIGTERM");
  auto f = std::make_shared<LaunchOptions>();
  auto file = std::make_shared<std::string>();
  auto data_root = std::make_shared<std::string>();
  auto deploy_dir = std::make_shared<std::string>();
  c->add_option("file", *file, "deployment file (.textproto)")->required();
  c->add_option("--host", f->host,
                "run this host's services here (default: every host; network-namespace hosts inside their namespace)");
  c->add_option("--data-root", *data_root, "${data} (default $MSK_DATA_ROOT, else ../shared/data beside the checkout)");
  c->add_option("--deploy-dir", *deploy_dir,
                "${deploy} and the base of relative config paths (default: the file's folder; for a generated copy)");
  c->add_option("--bin-dir", f->bin_dir, "where the programs are (default: beside msk-launch, then PATH)");
  c->add_option("--log-dir", f->log_dir,
                "each service's output goes to DIR/<service>.log (default: <deployment>-logs)");
  c->add_option("--seconds", f->seconds, "stop everything after this long (0: until Ctrl-C or SIGTERM)");
  c->add_flag("--quiet", f->quiet, "no live table; state changes only");
  return {c, [f, file, data_root, deploy_dir] {
            const auto d = deploy::read_deployment(*file, {.data_root = *data_root, .deploy_dir_as = *deploy_dir});
            Launcher launcher(d, *f);
            return launcher.run();
          }};
}

}  // namespace msk::launch::cli
