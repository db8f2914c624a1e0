// Reports of joint sweeps: CSV rows and an SVG plot of moment arms against angle.
#include <fibres/joint_sweep.hpp>

#include <io/svg_plot.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace msk::fibres {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

/// One muscle's fibres over the sweep: angle (deg) against their min, mean and max moment arm (cm).
io::BandSeries muscle_band(const MuscleSweep& s) {
  io::BandSeries b{.label = s.muscle, .x = {}, .low = {}, .mean = {}, .high = {}};
  for (Eigen::Index p = 0; p < s.moment_arms_m.rows(); ++p) {
    b.x.push_back(s.angles_rad[size_t(p)] * kDeg);
    b.low.push_back(100 * s.moment_arms_m.row(p).minCoeff());
    b.mean.push_back(100 * s.moment_arms_m.row(p).mean());
    b.high.push_back(100 * s.moment_arms_m.row(p).maxCoeff());
  }
  return b;
}

}  // namespace

void write_sweep_csv(const std::filesystem::path& path, const std::vector<MuscleSweep>& sweeps) {
  std::ostringstream csv;
  csv << "muscle,coordinate,pose,angle_deg,fibre,length_m,moment_arm_m\n";
  char buf[160];
  for (const auto& s : sweeps)
    for (Eigen::Index p = 0; p < s.lengths_m.rows(); ++p)
      for (Eigen::Index f = 0; f < s.lengths_m.cols(); ++f) {
        std::snprintf(buf, sizeof buf, ",%ld,%.6f,%ld,%.9g,%.9g\n", static_cast<long>(p),
                      s.angles_rad[size_t(p)] * kDeg, static_cast<long>(f), s.lengths_m(p, f), s.moment_arms_m(p, f));
        csv << s.muscle << ',' << s.coordinate << buf;
      }
  write_text(path, csv.str());
}

void write_moment_arm_svg(const std::filesystem::path& path, const std::vector<MuscleSweep>& sweeps,
                          const std::string& title) {
  if (sweeps.empty() || std::any_of(sweeps.begin(), sweeps.end(), [](const auto& s) { return s.angles_rad.empty(); }))
    throw std::invalid_argument("write_moment_arm_svg: nothing to plot");
  std::vector<io::BandSeries> bands;
  for (const auto& s : sweeps) bands.push_back(muscle_band(s));
  io::write_band_plot(path, bands,
                      {.title = title,
                       .x_label = sweeps.front().coordinate + " (deg)",
                       .y_label = "moment arm (cm): fibres' min-max band and mean"});
}

}  // namespace msk::fibres
