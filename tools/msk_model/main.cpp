// msk-model: inspect, validate, convert and publish patient models and meshes.
#include "inspect.hpp"
#include "publish.hpp"
#include "receive.hpp"
#include <model_sources/model_source.hpp>

#include <atlas/bundle.hpp>
#include <atlas/manifest.hpp>
#include <bus/errors.hpp>
#include <cli/bus_flags.hpp>
#include <io/error.hpp>
#include <io/mesh_file.hpp>

#include <CLI/CLI.hpp>

#include <iostream>

namespace {

void add_source(CLI::App* cmd, msk::cli::ModelSource& s) {
  cmd->add_option(
      "input", s.path,
      "a model bundle (.mskb), an atlas manifest (.textproto) or a mesh file (.vtk .vtp .stl .obj .ply .off)");
  cmd->add_flag("--phantom", s.phantom, "use the built-in phantom instead of a file");
  cmd->add_option("--osim", s.osim,
                  "an OpenSim model (.osim) instead of the input: bodies, markers and joints at its default pose")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--osim-meshes", s.osim_meshes, "with --osim: load the bodies' meshes (geometry/ beside the .osim)");
  cmd->add_option("--unit-m", s.unit_m, "metres per mesh-file unit (0.001 for files in mm)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--data-root", s.data_root, "where a manifest's files are (default: $MSK_DATA_ROOT, then beside it)");
}

// convert: the output's extension says what to write.
void convert_model(const msk::cli::ModelSource& src, const msk::model::PatientModel& model, const std::string& output) {
  if (msk::cli::is_bundle(output)) {
    msk::atlas::write_bundle(output, model, msk::cli::manifest_text_of(src));
  } else if (msk::cli::is_manifest(output)) {
    // A model built from a manifest gives that manifest back; any other is exported with its meshes.
    const std::string text = msk::cli::manifest_text_of(src);
    if (text.empty())
      msk::atlas::export_manifest(model, output);
    else
      msk::atlas::write_manifest_text(output, text);
  } else {
    if (model.meshes.size() != 1)
      throw std::invalid_argument("a mesh file holds one mesh; write a .mskb bundle or a .textproto manifest");
    msk::io::write_mesh(output, {.mesh = model.meshes[0].mesh});
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"msk-model: inspect, validate, convert and publish patient models and meshes"};
  app.require_subcommand(1);
  msk::cli::ModelSource src;
  bool no_repair = false, no_self = false;
  auto* inspect = app.add_subcommand("inspect", "print parts, landmarks, muscles and a validation report per mesh");
  add_source(inspect, src);
  inspect->add_flag("--no-repair", no_repair, "validate the meshes as stored, without repairing them first");
  inspect->add_flag("--no-self-intersections", no_self, "skip the self-intersection test (slow on large meshes)");
  auto* validate = app.add_subcommand("validate", "exit 0 when every mesh is a closed 2-manifold (after repair)");
  add_source(validate, src);
  validate->add_flag("--no-repair", no_repair, "validate the meshes as stored");
  std::string output;
  auto* convert = app.add_subcommand(
      "convert", "convert a mesh between formats, a model to a bundle (.mskb), or a bundle to a manifest (.textproto)");
  add_source(convert, src);
  convert
      ->add_option("output", output,
                   "output file: .vtp .stl .vtk .obj .ply .off (mesh), .mskb (bundle), .textproto (manifest)")
      ->required(false);
  msk::cli::BusFlags bus_flags;
  double seconds = 0;
  auto* publish = app.add_subcommand("publish", "put a model on the bus (keyed, transient-local parts)");
  add_source(publish, src);
  bus_flags.add_to(*publish);
  publish->add_option("--seconds", seconds, "how long to stay up for late joiners (0: until interrupted)");
  std::string subject;
  unsigned min_revision = 0;
  double timeout = 30;
  auto* receive = app.add_subcommand("receive", "wait for a complete model on the bus and print it");
  bus_flags.add_to(*receive);
  receive->add_option("--subject", subject, "the subject to wait for (default: the first announced)");
  receive->add_option("--min-revision", min_revision, "wait for at least this revision");
  receive->add_option("--timeout", timeout, "seconds to wait");
  CLI11_PARSE(app, argc, argv);
  auto bus_options = [&] { return bus_flags.participant("msk-model"); };
  if (*receive) {
    try {
      return msk::cli::receive(bus_options(), subject, min_revision, timeout);
    } catch (const std::exception& e) {
      std::cerr << "msk-model: " << e.what() << "\n";
      return 2;
    }
  }
  // With --phantom or --osim there is no input file: `convert --phantom out.mskb` names the output only.
  if (*convert && (src.phantom || !src.osim.empty()) && output.empty()) {
    output = src.path.string();
    src.path.clear();
  }
  if (*convert && output.empty()) {
    std::cerr << "msk-model convert: give the output file\n";
    return 2;
  }
  if (src.path.empty() && !src.phantom && src.osim.empty()) {
    std::cerr << "msk-model: give an input file, --osim or --phantom\n";
    return 2;
  }
  try {
    const auto model = msk::cli::load_model(src, &std::cerr);
    if (*inspect || *validate) {
      const int bad = msk::cli::inspect(model, !no_repair, *inspect && !no_self, std::cout);
      return *validate && bad > 0 ? 1 : 0;
    }
    if (*convert) {
      convert_model(src, model, output);
      std::cout << "msk-model: wrote " << output << "\n";
      return 0;
    }
    return msk::cli::publish(model, bus_options(), seconds);
  } catch (const std::exception& e) {
    std::cerr << "msk-model: " << e.what() << "\n";
    return 2;
  }
}
