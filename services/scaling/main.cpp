// msk-scaling: scales an atlas to a patient, writes the model (bundle, VTP) and prints the
// report; with --publish it stays on the bus as the scaling service.
#include "cli_inputs.hpp"
#include <scaling_node/scaling_node.hpp>

#include <atlas/bundle.hpp>
#include <bus/errors.hpp>
#include <cli/bus_flags.hpp>
#include <cli/main_failure.hpp>
#include <io/error.hpp>
#include <io/vtp.hpp>
#include <model/errors.hpp>
#include <runtime/run_loop.hpp>

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <thread>

namespace {

// A one-line progress bar on a terminal; silent otherwise.
void progress_bar(const std::string& stage, double fraction) {
  if (isatty(STDERR_FILENO) == 0) return;
  const int width = 30, done = static_cast<int>(fraction * width);
  std::fprintf(stderr, "\r[%.*s%*s] %3d%% %-12s", done, "##############################", width - done, "",
               static_cast<int>(fraction * 100), stage.c_str());
  if (fraction >= 1.0) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

void write_vtp_dir(const msk::model::PatientModel& m, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  for (const auto& part : m.meshes) msk::io::write_vtp(dir / (part.name + ".vtp"), {.mesh = part.mesh});
}

struct Bus {
  bool publish = false;
  msk::cli::BusFlags flags;
  double seconds = 0;
};

int serve(const msk::model::PatientModel& atlas, const msk::scaling::PatientLandmarks& patient,
          const msk::scaling::ScalingOptions& options, const Bus& b) {
  const bus::ParticipantOptions po = b.flags.participant("msk-scaling");
  bus::Participant participant(po);
  msk::scaling::ScalingNode node(participant, atlas, options);
  const auto& r = node.rescale(patient, options.method);
  std::printf("%smsk-scaling: published '%s' revision %u on domain %u; listening on %s and %s\n",
              msk::scaling::to_text(r.report).c_str(), r.model.subject.c_str(), r.model.revision, po.domain,
              msk::scaling::topics::landmarks, msk::scaling::topics::request);
  std::fflush(stdout);
  msk::runtime::run_loop("msk-scaling", {.seconds = b.seconds, .quiet = true},
                         {.spin =
                              [&](std::chrono::milliseconds timeout) {
                                if (node.poll() > 0) {
                                  std::printf("%s", msk::scaling::to_text(node.last()->report).c_str());
                                  std::fflush(stdout);
                                }
                                // The node's readers are polled: a short sleep, not the whole timeout.
                                std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(50)));
                                return uint64_t{0};
                              },
                          .last_error = [&] { return node.last_error(); },
                          .status = &node.status()});
  return 0;
}

}  // namespace

int main(int argc, char** argv) try {
  CLI::App app{"msk-scaling: scale an atlas to a patient (marker-pair, Laplacian or thin-plate spline)"};
  msk::scaling::cli::AtlasSource atlas_src;
  msk::scaling::cli::PatientSource patient_src;
  std::string method = "laplacian", bundle, vtp_dir;
  bool multi = false, no_inter = false, quiet = false;
  double decimation = 0.1;
  Bus b;
  app.add_option("--atlas", atlas_src.file, "atlas manifest (.textproto) or bundle (.mskb)");
  app.add_flag("--phantom", atlas_src.phantom, "the built-in phantom atlas");
  app.add_option("--data-root", atlas_src.data_root, "where a manifest's files are (default $MSK_DATA_ROOT)");
  app.add_option("--landmarks", patient_src.landmarks,
                 "patient landmarks: CSV (name,x,y,z[,kind,offset,weight]) or Slicer .mrk.json");
  app.add_option("--unit-m", patient_src.unit_m, "metres per CSV unit (0.001 for mm)");
  app.add_option("--static-trial", patient_src.static_trial,
                 "static trial (.c3d/.trc) whose averaged markers are the landmarks");
  app.add_option("--mapping", patient_src.mapping, "marker,landmark[,kind,offset_mm,weight] CSV for --static-trial");
  app.add_option("--first-frame", patient_src.first_frame, "first trial row averaged");
  app.add_option("--frames", patient_src.frames, "trial rows averaged (0: all)");
  app.add_flag("--phantom-patient", patient_src.phantom_patient,
               "the built-in phantom patient (femur +15 %, pelvis -10 % wide)");
  app.add_option("--hip-centre", patient_src.hip_centre,
                 "add this atlas landmark (e.g. HJC) by hip-centre regression from R/L_ASIS, R/L_PSIS");
  app.add_option("--hip-regression", patient_src.hip_regression, "harrington (default) or bell");
  app.add_option(
      "--sphere-fit", patient_src.sphere_fits,
      "NAME=points.csv: add landmark NAME as the centre of a sphere fitted to the points (e.g. a femoral head)");
  app.add_option("--method", method, "laplacian (default), marker-pair or tps");
  app.add_flag("--multi-resolution", multi, "Laplacian: solve on decimated surfaces, transfer to full resolution");
  app.add_option("--decimation", decimation, "triangles kept on the low-resolution surfaces (0-1]");
  app.add_flag("--no-inter-surface", no_inter, "Laplacian: leave out the inter-surface constraints");
  std::string low_res, prepare_low_res;
  app.add_option("--low-resolution", low_res,
                 "with --multi-resolution: a prepared low-resolution atlas bundle (no decimation)");
  app.add_option("--prepare-low-resolution", prepare_low_res,
                 "decimate the atlas (--decimation) into this bundle for --low-resolution, then exit");
  app.add_option("--bundle", bundle, "write the scaled model as a bundle (.mskb)");
  app.add_option("--vtp-dir", vtp_dir, "write every scaled mesh as <name>.vtp into this folder");
  app.add_flag("--publish", b.publish, "publish the model and stay up as the scaling service");
  b.flags.add_to(app);
  app.add_option("--seconds", b.seconds, "with --publish: stay up this long (0: until Ctrl-C)");
  app.add_flag("--quiet", quiet, "no progress bar");
  CLI11_PARSE(app, argc, argv);
  msk::runtime::install_stop_signals();
  const auto atlas = msk::scaling::cli::load_atlas(atlas_src);
  if (!prepare_low_res.empty()) {
    msk::atlas::write_bundle(prepare_low_res, msk::scaling::decimate_atlas(atlas, decimation));
    std::printf("msk-scaling: wrote the low-resolution atlas %s\n", prepare_low_res.c_str());
    return 0;
  }
  std::optional<msk::model::PatientModel> low;
  if (!low_res.empty()) low = msk::atlas::read_bundle(low_res);
  const auto patient = msk::scaling::cli::load_patient(patient_src, atlas);
  msk::scaling::ScalingOptions options{.method = msk::scaling::parse_method(method)};
  options.laplacian.multi_resolution = multi;
  options.laplacian.decimation_ratio = decimation;
  options.laplacian.inter_surface = !no_inter;
  if (low) options.laplacian.low_resolution = &*low;
  if (!quiet) options.progress = progress_bar;
  options.cancelled = [] { return msk::runtime::stop_requested(); };
  if (b.publish) return serve(atlas, patient, options, b);
  const auto result = msk::scaling::scale_model(atlas, patient, options);
  if (!quiet) progress_bar("done", 1.0);
  std::printf("%s", msk::scaling::to_text(result.report).c_str());
  if (!bundle.empty()) msk::atlas::write_bundle(bundle, result.model);
  if (!vtp_dir.empty()) write_vtp_dir(result.model, vtp_dir);
  return 0;
} catch (const msk::scaling::ScalingCancelled&) {
  std::fprintf(stderr, "\nmsk-scaling: stopped (Ctrl-C)\n");
  return 130;
} catch (const std::exception& e) {
  return msk::cli::report_failure("msk-scaling", e, 2);
}
