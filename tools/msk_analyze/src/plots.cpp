#include <analysis/plots.hpp>

#include <io/svg_plot.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace msk::analysis {
namespace {

// Adds the least, mean and greatest of `values` at x (nothing finite: a gap).
void add_point(io::BandSeries& b, double x, const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, sum = 0;
  size_t n = 0;
  for (const double v : values)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v), sum += v, ++n;
  const double gap = std::numeric_limits<double>::quiet_NaN();
  b.x.push_back(x);
  b.low.push_back(n ? lo : gap);
  b.mean.push_back(n ? sum / static_cast<double>(n) : gap);
  b.high.push_back(n ? hi : gap);
}

// A muscle's band over the trial: per frame of `by_frame`, the values `values_of` gives for it.
template <class Map, class Values>
io::BandSeries band_over_trial(const TrialTables& t, const std::string& muscle, const Map& by_frame,
                               Values&& values_of) {
  io::BandSeries band{.label = muscle, .x = {}, .low = {}, .mean = {}, .high = {}};
  for (const auto& [frame, figures] : by_frame) add_point(band, t.time_of(frame), values_of(figures));
  return band;
}

std::filesystem::path plot(const TrialTables& t, const std::string& file, const io::BandSeries& band,
                           const std::string& title, const std::string& y_label, const std::filesystem::path& dir) {
  const auto path = dir / (t.trial() + "_" + file + ".svg");
  io::write_band_plot(path, {band}, {.title = t.trial() + ": " + title, .x_label = "time (s)", .y_label = y_label});
  return path;
}

std::filesystem::path strain_plot(const TrialTables& t, const std::string& muscle, const MuscleFigures& m,
                                  const std::filesystem::path& dir) {
  const auto band = band_over_trial(t, muscle, m.fibres, [&](const std::vector<double>& lengths) {
    std::vector<double> strain;
    for (size_t f = 0; f < std::min(lengths.size(), m.rest_lengths.size()); ++f)
      strain.push_back(100 * (lengths[f] / m.rest_lengths[f] - 1));
    return strain;
  });
  return plot(t, muscle + "_FibreStrain", band,
              muscle + " fibre strain (" + std::to_string(m.rest_lengths.size()) + " fibres)",
              "strain (%): fibres' min-max band and mean", dir);
}

std::filesystem::path fibre_moment_arm_plot(const TrialTables& t, const std::string& muscle, const MuscleFigures& m,
                                            const std::string& coordinate, const std::filesystem::path& dir) {
  const auto band = band_over_trial(t, muscle, m.fibre_moment_arms, [&](const auto& arms) {
    std::vector<double> cm;
    if (const auto it = arms.find(coordinate); it != arms.end())
      for (const double r : it->second) cm.push_back(100 * r);
    return cm;
  });
  return plot(
      t, muscle + "_FibreMomentArm_" + coordinate, band,
      muscle + " fibre moment arm about " + coordinate + " (" + std::to_string(m.rest_lengths.size()) + " fibres)",
      "moment arm (cm, -dl/dq): fibres' min-max band and mean", dir);
}

std::filesystem::path moment_arm_plot(const TrialTables& t, const std::string& muscle, const MuscleFigures& m,
                                      const std::string& coordinate, const std::filesystem::path& dir) {
  size_t lines = 0;
  const auto band = band_over_trial(t, muscle, m.lines, [&](const std::vector<LineFigures>& figures) {
    std::vector<double> arms;
    for (const auto& l : figures) {
      const auto it = l.moment_arms_m.find(coordinate);
      arms.push_back(it == l.moment_arms_m.end() ? 0.0 : 100 * it->second);
    }
    lines = std::max(lines, figures.size());
    return arms;
  });
  return plot(t, muscle + "_MomentArm_" + coordinate, band,
              muscle + " moment arm about " + coordinate + " (" + std::to_string(lines) +
                  (lines == 1 ? " line of action)" : " lines of action)"),
              "moment arm (cm, -dl/dq): lines' min-max band and mean", dir);
}

}  // namespace

std::vector<std::filesystem::path> write_plots(const TrialTables& tables, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  std::vector<std::filesystem::path> out;
  for (const auto& muscle : tables.muscles()) {
    const auto* m = tables.figures(muscle);
    if (!m->fibres.empty()) out.push_back(strain_plot(tables, muscle, *m, dir));
    std::set<std::string> coordinates;
    for (const auto& [frame, lines] : m->lines)
      for (const auto& l : lines)
        for (const auto& [q, r] : l.moment_arms_m) coordinates.insert(q);
    for (const auto& q : coordinates) out.push_back(moment_arm_plot(tables, muscle, *m, q, dir));
    std::set<std::string> fibre_coordinates;
    for (const auto& [frame, arms] : m->fibre_moment_arms)
      for (const auto& [q, r] : arms) fibre_coordinates.insert(q);
    for (const auto& q : fibre_coordinates) out.push_back(fibre_moment_arm_plot(tables, muscle, *m, q, dir));
  }
  return out;
}

}  // namespace msk::analysis
