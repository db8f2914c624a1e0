#pragma once
/// \file Line plots with bands as SVG: per series a mean curve and the band between a low and a
/// high curve (e.g. the fibres of a muscle: their mean and their min–max range), on shared
/// axes with a grid, a title, axis labels and a legend. Values are plotted in the units given.
#include <filesystem>
#include <string>
#include <vector>

namespace msk::io {

/// One series: x and, per x, its low, mean and high value.
struct BandSeries {
  std::string label;
  std::vector<double> x, low, mean, high;
};

/// The words of a plot.
struct PlotText {
  std::string title, x_label, y_label;
};

/// The plot as SVG text (800 × 420). Non-finite points are left out of the curves.
/// \throws std::invalid_argument when there is no series, a series has no point, or its four
///   sequences differ in length.
std::string format_band_plot(const std::vector<BandSeries>& series, const PlotText& text);

/// Writes format_band_plot(series, text) to `path`.
/// \throws as format_band_plot; IoError naming the file when it cannot be written.
void write_band_plot(const std::filesystem::path& path, const std::vector<BandSeries>& series, const PlotText& text);

}  // namespace msk::io
