// Reports of joint sweeps: CSV rows and an SVG plot of moment arms against angle.
#include <fibres/joint_sweep.hpp>

#include <algorithm>
#include <array>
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

/// Maps data coordinates onto the plot area.
struct Axes {
  double x0, x1, y0, y1;
  static constexpr double left = 70, right = 620, top = 40, bottom = 380;
  double x(double v) const { return left + (v - x0) / (x1 - x0) * (right - left); }
  double y(double v) const { return bottom - (v - y0) / (y1 - y0) * (bottom - top); }
};

Axes axes_for(const std::vector<MuscleSweep>& sweeps) {
  Axes a{1e300, -1e300, 1e300, -1e300};
  for (const auto& s : sweeps) {
    for (const double t : s.angles_rad) a.x0 = std::min(a.x0, t * kDeg), a.x1 = std::max(a.x1, t * kDeg);
    a.y0 = std::min(a.y0, 100 * s.moment_arms_m.minCoeff());
    a.y1 = std::max(a.y1, 100 * s.moment_arms_m.maxCoeff());
  }
  if (!(a.x1 > a.x0)) a.x1 = a.x0 + 1;
  a.y0 = std::floor(std::min(a.y0, 0.0)), a.y1 = std::ceil(std::max(a.y1, 0.0));
  if (!(a.y1 > a.y0)) a.y1 = a.y0 + 1;
  return a;
}

void grid(std::ostringstream& svg, const Axes& a) {
  char buf[256];
  for (double v = a.y0; v <= a.y1 + 1e-9; v += std::max(1.0, std::round((a.y1 - a.y0) / 8))) {
    std::snprintf(buf, sizeof buf,
                  "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#ddd'/><text x='%.1f' y='%.1f' "
                  "font-size='11' text-anchor='end'>%g</text>\n",
                  Axes::left, a.y(v), Axes::right, a.y(v), Axes::left - 5, a.y(v) + 4, v);
    svg << buf;
  }
  const double step = (a.x1 - a.x0) > 40 ? 10 : 5;
  for (double v = std::ceil(a.x0 / step) * step; v <= a.x1 + 1e-9; v += step) {
    std::snprintf(buf, sizeof buf,
                  "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#eee'/><text x='%.1f' y='%.1f' "
                  "font-size='11' text-anchor='middle'>%g</text>\n",
                  a.x(v), Axes::top, a.x(v), Axes::bottom, a.x(v), Axes::bottom + 15, v);
    svg << buf;
  }
}

/// The min–max band and the mean line of one muscle.
void muscle_curves(std::ostringstream& svg, const Axes& a, const MuscleSweep& s, const char* colour, int row) {
  const Eigen::Index n = s.moment_arms_m.rows();
  std::ostringstream band, mean;
  for (Eigen::Index p = 0; p < n; ++p)
    band << a.x(s.angles_rad[size_t(p)] * kDeg) << ',' << a.y(100 * s.moment_arms_m.row(p).maxCoeff()) << ' ';
  for (Eigen::Index p = n - 1; p >= 0; --p)
    band << a.x(s.angles_rad[size_t(p)] * kDeg) << ',' << a.y(100 * s.moment_arms_m.row(p).minCoeff()) << ' ';
  for (Eigen::Index p = 0; p < n; ++p)
    mean << a.x(s.angles_rad[size_t(p)] * kDeg) << ',' << a.y(100 * s.moment_arms_m.row(p).mean()) << ' ';
  svg << "<polygon points='" << band.str() << "' fill='" << colour << "' fill-opacity='0.25' stroke='none'/>\n"
      << "<polyline points='" << mean.str() << "' fill='none' stroke='" << colour << "' stroke-width='2'/>\n"
      << "<text x='640' y='" << 60 + 18 * row << "' font-size='12' fill='" << colour << "'>" << s.muscle << "</text>\n";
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
  static constexpr std::array<const char*, 6> colours{"#7b3294", "#1b9e77", "#0571b0", "#ca0020", "#e66101", "#4d4d4d"};
  const Axes a = axes_for(sweeps);
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='800' height='420' font-family='sans-serif'>\n"
      << "<rect width='800' height='420' fill='white'/>\n"
      << "<text x='345' y='22' font-size='14' text-anchor='middle'>" << title << "</text>\n";
  grid(svg, a);
  for (size_t i = 0; i < sweeps.size(); ++i)
    muscle_curves(svg, a, sweeps[i], colours[i % colours.size()], static_cast<int>(i));
  svg << "<text x='345' y='410' font-size='12' text-anchor='middle'>" << sweeps.front().coordinate
      << " (deg)</text>\n<text x='18' y='210' font-size='12' transform='rotate(-90 18 210)' "
         "text-anchor='middle'>moment arm (cm): fibres' min-max band and mean</text>\n</svg>\n";
  write_text(path, svg.str());
}

}  // namespace msk::fibres
