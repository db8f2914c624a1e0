#include <fusion/source/coordinate_markers.hpp>
#include <fusion/source/inputs.hpp>

#include <atlas/bundle.hpp>
#include <atlas/manifest.hpp>
#include <io/c3d.hpp>
#include <io/mot.hpp>
#include <io/osim.hpp>
#include <io/trc.hpp>
#include <model/phantom.hpp>

#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace msk::fusion::source {
namespace {

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "(none)" : s;
}

io::MarkerTrial phantom_walk(const model::PatientModel& model, const InputOptions& o) {
  if (!(std::isfinite(o.noise_mm) && o.noise_mm >= 0))
    throw std::invalid_argument("phantom walk: noise " + std::to_string(o.noise_mm) + " mm is not >= 0");
  if (o.gap_every < 0) throw std::invalid_argument("phantom walk: gap-every " + std::to_string(o.gap_every) + " < 0");
  const model::PhantomTrial p = model::make_phantom_trial(model, {.rate_hz = o.phantom_rate_hz,
                                                                  .frames = o.phantom_frames,
                                                                  .marker_noise_m = o.noise_mm / 1000.0,
                                                                  .gap_every = o.gap_every});
  io::MarkerTrial t;
  t.resize(static_cast<Eigen::Index>(p.positions.size()), static_cast<Eigen::Index>(p.marker_names.size()));
  t.marker_names = p.marker_names;
  t.frame_rate_hz = p.rate_hz;
  t.source = "phantom walk";
  t.first_frame = 1;
  for (Eigen::Index f = 0; f < t.frame_count(); ++f) {
    t.times_s[f] = p.times_s[f];
    for (Eigen::Index m = 0; m < t.marker_count(); ++m) {
      if (p.valid[f][m])
        t.set_position(f, m, p.positions[f][m]);
      else
        t.set_gap(f, m);
    }
  }
  return t;
}

model::PatientModel load_model(const InputOptions& o) {
  const int sources = int(o.phantom) + int(!o.manifest.empty()) + int(!o.bundle.empty());
  if (sources != 1)
    throw std::invalid_argument("--mot needs exactly one model: --phantom, --manifest, --bundle or --osim");
  if (o.phantom) return model::make_phantom_model();
  if (!o.bundle.empty()) return atlas::read_bundle(o.bundle);
  return atlas::resolve_manifest(o.manifest, {.data_root = o.data_root, .repair_meshes = false});
}

}  // namespace

LoadedInput load_input(const InputOptions& o) {
  const bool mot = !o.mot.empty();
  const int inputs = int(!o.trc.empty()) + int(!o.c3d.empty()) + int(mot || o.phantom);
  if (inputs != 1 || (!mot && (!o.manifest.empty() || !o.bundle.empty() || !o.osim.empty())))
    throw std::invalid_argument(
        "give exactly one input: --trc FILE, --c3d FILE, --phantom, or --mot FILE with --phantom, --manifest, "
        "--bundle or --osim");
  LoadedInput in;
  // A .mot through a model: its markers, and which columns it took.
  const auto take = [&](CoordinateMarkers&& cm, const io::CoordinateTrial& coordinates, const std::string& subject,
                        const std::string& model) {
    in.notes = coordinates.warnings;
    in.notes.push_back("coordinates used: " + join(cm.mapping.used) + "; ignored columns: " + join(cm.mapping.ignored) +
                       "; at rest: " + join(cm.mapping.at_rest));
    in.trial = std::move(cm.trial);
    in.subject = subject.empty() ? std::filesystem::path(o.mot).stem().string() : subject;
    in.source = o.mot + " through " + model;
  };
  if (mot && !o.osim.empty()) {
    if (o.phantom || !o.manifest.empty() || !o.bundle.empty())
      throw std::invalid_argument("--mot needs exactly one model: --phantom, --manifest, --bundle or --osim");
    const io::OsimModel model = io::read_osim(o.osim);
    const io::CoordinateTrial coordinates = io::read_mot(o.mot);
    take(markers_from_osim_coordinates(model, coordinates, o.mot_rate_hz), coordinates, model.name, o.osim);
  } else if (mot) {
    const model::PatientModel model = load_model(o);
    const io::CoordinateTrial coordinates = io::read_mot(o.mot);
    take(markers_from_coordinates(model, coordinates, o.mot_rate_hz), coordinates, model.subject,
         model.source.empty() ? model.subject : model.source);
  } else if (o.phantom) {
    const model::PatientModel model = model::make_phantom_model();
    in.trial = phantom_walk(model, o);
    in.subject = model.subject;
    in.source = in.trial.source;
  } else if (!o.trc.empty()) {
    auto r = io::read_trc(o.trc);
    in.trial = std::move(r.trial);
    in.notes = std::move(r.warnings);
    in.subject = std::filesystem::path(o.trc).stem().string();
    in.source = o.trc;
  } else {
    auto r = io::read_c3d(o.c3d, {.keep_parameters = false});
    in.trial = std::move(r.trial);
    in.notes = std::move(r.warnings);
    in.subject = std::filesystem::path(o.c3d).stem().string();
    in.source = o.c3d;
  }
  return in;
}

}  // namespace msk::fusion::source
