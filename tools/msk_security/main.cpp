// msk-security: creates and maintains the DDS Security material of a deployment.
//   msk-security create FILE [--out DIR]          CAs, governance, every identity and its permissions
//   msk-security rotate FILE NAME [--out DIR]     a new key and certificate for one identity
//   msk-security add FILE NAME --as ROLE --vendor V   an identity outside the services (a monitor, ...)
//   msk-security check DIR                        checks an identity folder as a participant would
#include <deploy_security/material.hpp>
#include <security/check.hpp>
#include <security/files.hpp>
#include <security/pki.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

namespace {

namespace ds = msk::deploy_security;

struct Common {
  std::string file;
  std::string out;
  int days = 365;

  void add_to(CLI::App& c) {
    c.add_option("file", file, "the deployment file")->required();
    c.add_option("--out", out, "the security folder (default: the deployment's security { dir })");
    c.add_option("--days", days, "how long identity certificates and permissions stay valid")->check(CLI::Range(1, 36500));
  }
  msk::deploy::Deployment deployment() const { return msk::deploy::read_deployment(file, {.check_files = false}); }
  std::filesystem::path folder(const msk::deploy::Deployment& d) const {
    if (!out.empty()) return out;
    if (d.security_dir.empty())
      throw std::invalid_argument(file + " has no security { dir }; name the folder with --out");
    return d.security_dir;
  }
  ds::Lifetime lifetime() const { return {.identities = std::chrono::hours(24 * days)}; }
};

void print_identity(const std::filesystem::path& dir) {
  const auto cert = msk::security::Certificate::read_pem(msk::security::files_in(dir).identity_certificate);
  std::printf("%s: %s\n", dir.string().c_str(), cert.subject().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("msk-security: the DDS Security material of a deployment");
  app.require_subcommand(1);
  Common create_flags, rotate_flags, add_flags;
  bool replace = false;
  auto* create = app.add_subcommand("create", "CAs, governance, one identity per service instance and tool");
  create_flags.add_to(*create);
  create->add_flag("--replace", replace, "replace existing CAs (every identity is re-issued)");
  std::string name, role, vendor = "cyclone", check_dir;
  auto* rotate = app.add_subcommand("rotate", "a new key and certificate for one identity; the others stay");
  rotate_flags.add_to(*rotate);
  rotate->add_option("name", name, "the service instance or tool identity")->required();
  auto* add = app.add_subcommand("add", "an identity outside the deployment's services");
  add_flags.add_to(*add);
  add->add_option("name", name, "its name (the folder and the certificate's CN)")->required();
  add->add_option("--as", role, "its permissions: a program's (msk-viewer, \"msk-bag play\", ...), monitor, operator (msk-bag control) or launcher")->required();
  add->add_option("--vendor", vendor, "the vendor it will run on (cyclone, fastdds)");
  auto* check = app.add_subcommand("check", "check an identity folder as a participant would at start");
  check->add_option("dir", check_dir, "the identity folder")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    if (create->parsed()) {
      const auto d = create_flags.deployment();
      const auto dir = create_flags.folder(d);
      ds::create(d, dir, create_flags.lifetime(), replace);
      for (const auto& i : ds::deployment_identities(d)) print_identity(dir / i.name);
    } else if (rotate->parsed()) {
      const auto d = rotate_flags.deployment();
      ds::issue(d, rotate_flags.folder(d), ds::find_identity(d, name), rotate_flags.lifetime());
      print_identity(rotate_flags.folder(d) / name);
    } else if (add->parsed()) {
      const auto d = add_flags.deployment();
      ds::issue(d, add_flags.folder(d), ds::identity_as(d, name, role, vendor), add_flags.lifetime());
      print_identity(add_flags.folder(d) / name);
    } else {
      msk::security::check_security_files(msk::security::files_in(check_dir));
      print_identity(check_dir);
      std::printf("ok\n");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-security: %s\n", e.what());
    return 1;
  }
  return 0;
}
