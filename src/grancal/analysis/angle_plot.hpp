#pragma once
// angle.png of a run: the line-fit angle of every sample against time, with the headline
// window (headline.hpp) shaded, its mean as a line and the mean +- standard error as a
// band, the first avalanche marked, and the headline written above the plot.
#include <filesystem>
#include <span>
#include <string>

#include "grancal/analysis/headline.hpp"
#include "grancal/io/png.hpp"

namespace grancal::analysis {

struct AnglePlotSettings {
  int width_px = 900, height_px = 500;
  std::string title;  // e.g. the case name
};

// Throws grancal::Error for an empty or mismatched series.
io::Image render_angle_plot(std::span<const double> times, std::span<const double> angles_deg, const HeadlineAngle& headline,
                            const AnglePlotSettings& settings = {});
void write_angle_plot_png(const std::filesystem::path& path, std::span<const double> times, std::span<const double> angles_deg,
                          const HeadlineAngle& headline, const AnglePlotSettings& settings = {});

// Tick positions: a round step (1, 2 or 5 x 10^k) giving about `count` ticks over [lo, hi].
double tick_step(double lo, double hi, int count = 5);

}  // namespace grancal::analysis
