#include <io/svg_plot.hpp>

#include "file_write.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace msk::io {
namespace {

// Plot area in SVG units; data coordinates map onto it.
struct Axes {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  static constexpr double left = 70, right = 620, top = 40, bottom = 380;
  double x(double v) const { return left + (v - x0) / (x1 - x0) * (right - left); }
  double y(double v) const { return bottom - (v - y0) / (y1 - y0) * (bottom - top); }
};

// A round grid step (1, 2 or 5 × 10^k) giving about 8 lines over `range`.
double nice_step(double range) {
  const double raw = range / 8;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

Axes axes_for(const std::vector<BandSeries>& series) {
  Axes a;
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i])) continue;
      a.x0 = std::min(a.x0, s.x[i]), a.x1 = std::max(a.x1, s.x[i]);
      for (const double v : {s.low[i], s.mean[i], s.high[i]})
        if (std::isfinite(v)) a.y0 = std::min(a.y0, v), a.y1 = std::max(a.y1, v);
    }
  if (a.x0 > a.x1) a.x0 = 0, a.x1 = 1;
  if (a.y0 > a.y1) a.y0 = 0, a.y1 = 1;
  if (!(a.x1 > a.x0)) a.x1 = a.x0 + 1;
  if (!(a.y1 > a.y0)) a.y0 -= 0.5, a.y1 += 0.5;
  const double step = nice_step(a.y1 - a.y0);
  a.y0 = std::floor(a.y0 / step) * step, a.y1 = std::ceil(a.y1 / step) * step;
  return a;
}

void grid(std::ostringstream& svg, const Axes& a) {
  char buf[256];
  const double ys = nice_step(a.y1 - a.y0), xs = nice_step(a.x1 - a.x0);
  for (double v = a.y0; v <= a.y1 + ys * 1e-6; v += ys) {
    std::snprintf(buf, sizeof buf,
                  "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#ddd'/><text x='%.1f' y='%.1f' "
                  "font-size='11' text-anchor='end'>%g</text>\n",
                  Axes::left, a.y(v), Axes::right, a.y(v), Axes::left - 5, a.y(v) + 4, std::abs(v) < ys * 1e-6 ? 0 : v);
    svg << buf;
  }
  for (double v = std::ceil(a.x0 / xs) * xs; v <= a.x1 + xs * 1e-6; v += xs) {
    std::snprintf(buf, sizeof buf,
                  "<line x1='%.1f' y1='%.1f' x2='%.1f' y2='%.1f' stroke='#eee'/><text x='%.1f' y='%.1f' "
                  "font-size='11' text-anchor='middle'>%g</text>\n",
                  a.x(v), Axes::top, a.x(v), Axes::bottom, a.x(v), Axes::bottom + 15, std::abs(v) < xs * 1e-6 ? 0 : v);
    svg << buf;
  }
}

std::string escaped(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

// The band (high curve out, low curve back) and the mean curve of one series.
void curves(std::ostringstream& svg, const Axes& a, const BandSeries& s, const char* colour, int row) {
  std::ostringstream band, mean;
  const size_t n = s.x.size();
  for (size_t i = 0; i < n; ++i)
    if (std::isfinite(s.x[i]) && std::isfinite(s.high[i])) band << a.x(s.x[i]) << ',' << a.y(s.high[i]) << ' ';
  for (size_t i = n; i-- > 0;)
    if (std::isfinite(s.x[i]) && std::isfinite(s.low[i])) band << a.x(s.x[i]) << ',' << a.y(s.low[i]) << ' ';
  for (size_t i = 0; i < n; ++i)
    if (std::isfinite(s.x[i]) && std::isfinite(s.mean[i])) mean << a.x(s.x[i]) << ',' << a.y(s.mean[i]) << ' ';
  svg << "<polygon points='" << band.str() << "' fill='" << colour << "' fill-opacity='0.25' stroke='none'/>\n"
      << "<polyline points='" << mean.str() << "' fill='none' stroke='" << colour << "' stroke-width='2'/>\n"
      << "<text x='640' y='" << 60 + 18 * row << "' font-size='12' fill='" << colour << "'>" << escaped(s.label)
      << "</text>\n";
}

}  // namespace

std::string format_band_plot(const std::vector<BandSeries>& series, const PlotText& text) {
  if (series.empty()) throw std::invalid_argument("band plot '" + text.title + "': no series");
  for (const auto& s : series)
    if (s.x.empty() || s.low.size() != s.x.size() || s.mean.size() != s.x.size() || s.high.size() != s.x.size())
      throw std::invalid_argument("band plot '" + text.title + "': series '" + s.label +
                                  "' is empty or its x, low, mean and high differ in length");
  static constexpr std::array<const char*, 6> colours{"#7b3294", "#1b9e77", "#0571b0", "#ca0020", "#e66101", "#4d4d4d"};
  const Axes a = axes_for(series);
  std::ostringstream svg;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='800' height='420' font-family='sans-serif'>\n"
      << "<rect width='800' height='420' fill='white'/>\n"
      << "<text x='345' y='22' font-size='14' text-anchor='middle'>" << escaped(text.title) << "</text>\n";
  grid(svg, a);
  for (size_t i = 0; i < series.size(); ++i)
    curves(svg, a, series[i], colours[i % colours.size()], static_cast<int>(i));
  svg << "<text x='345' y='410' font-size='12' text-anchor='middle'>" << escaped(text.x_label)
      << "</text>\n<text x='18' y='210' font-size='12' transform='rotate(-90 18 210)' text-anchor='middle'>"
      << escaped(text.y_label) << "</text>\n</svg>\n";
  return svg.str();
}

void write_band_plot(const std::filesystem::path& path, const std::vector<BandSeries>& series, const PlotText& text) {
  detail::write_file(path, format_band_plot(series, text));
}

}  // namespace msk::io
