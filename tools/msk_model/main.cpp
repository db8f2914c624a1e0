// msk-model: inspect, validate, convert and publish patient models and meshes.
#include "inspect.hpp"
#include "publish.hpp"
#include "sources.hpp"

#include <atlas/bundle.hpp>
#include <bus/errors.hpp>
#include <io/error.hpp>
#include <io/mesh_file.hpp>

#include <CLI/CLI.hpp>

#include <iostream>

namespace {

struct Source {
  std::string path;
  bool phantom = false;
  double unit_m = 1.0;
};

void add_source(CLI::App* cmd, Source& s) {
  cmd->add_option("input", s.path, "a model bundle (.mskb) or a mesh file (.vtk .vtp .stl .obj .ply .off)");
  cmd->add_flag("--phantom", s.phantom, "use the built-in phantom instead of a file");
  cmd->add_option("--unit-m", s.unit_m, "metres per mesh-file unit (0.001 for files in mm)")->check(CLI::PositiveNumber);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"msk-model: inspect, validate, convert and publish patient models and meshes"};
  app.require_subcommand(1);
  Source src;
  bool no_repair = false, no_self = false;
  auto* inspect = app.add_subcommand("inspect", "print parts, landmarks, muscles and a validation report per mesh");
  add_source(inspect, src);
  inspect->add_flag("--no-repair", no_repair, "validate the meshes as stored, without repairing them first");
  inspect->add_flag("--no-self-intersections", no_self, "skip the self-intersection test (slow on large meshes)");
  auto* validate = app.add_subcommand("validate", "exit 0 when every mesh is a closed 2-manifold (after repair)");
  add_source(validate, src);
  validate->add_flag("--no-repair", no_repair, "validate the meshes as stored");
  std::string output;
  auto* convert = app.add_subcommand("convert", "convert a mesh between formats, or a model to a bundle (.mskb)");
  add_source(convert, src);
  convert->add_option("output", output, "output file: .vtp .stl (mesh) or .mskb (bundle)")->required();
  std::string vendor, config;
  int domain = -1;
  double seconds = 0;
  auto* publish = app.add_subcommand("publish", "put a model on the bus (keyed, transient-local parts)");
  add_source(publish, src);
  publish->add_option("--vendor", vendor, "cyclone or fastdds (default: $MSK_DDS_VENDOR or cyclone)");
  publish->add_option("--domain", domain, "DDS domain id");
  publish->add_option("--config", config, "vendor config file (see deploy/)");
  publish->add_option("--seconds", seconds, "how long to stay up for late joiners (0: until interrupted)");
  CLI11_PARSE(app, argc, argv);
  if (src.path.empty() && !src.phantom) {
    std::cerr << "msk-model: give an input file or --phantom\n";
    return 2;
  }
  try {
    const auto model = msk::cli::load_model(src.path, src.phantom, src.unit_m);
    if (*inspect || *validate) {
      const int bad = msk::cli::inspect(model, !no_repair, *inspect && !no_self, std::cout);
      return *validate && bad > 0 ? 1 : 0;
    }
    if (*convert) {
      if (msk::cli::is_bundle(output)) {
        msk::atlas::write_bundle(output, model);
      } else {
        if (model.meshes.size() != 1) throw std::invalid_argument("a mesh file holds one mesh; write a .mskb bundle");
        msk::io::write_mesh(output, {.mesh = model.meshes[0].mesh});
      }
      std::cout << "msk-model: wrote " << output << "\n";
      return 0;
    }
    bus::ParticipantOptions opts = bus::options_from_environment({.name = "msk-model"});
    if (!vendor.empty()) opts.vendor = bus::parse_vendor(vendor);
    if (domain >= 0) opts.domain = static_cast<uint32_t>(domain);
    if (!config.empty()) opts.config_file = config;
    return msk::cli::publish(model, opts, seconds);
  } catch (const std::exception& e) {
    std::cerr << "msk-model: " << e.what() << "\n";
    return 2;
  }
}
