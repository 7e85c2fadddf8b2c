#include "grancal/analysis/angle_plot.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "grancal/core/error.hpp"

namespace grancal::analysis {

namespace {

constexpr io::Rgb black{0, 0, 0}, grid{225, 225, 225}, window_fill{218, 232, 250}, band_fill{250, 200, 160},
    mean_line{200, 40, 0}, series_line{30, 30, 30}, avalanche_line{120, 120, 120};

struct Axes {
  int left, right, top, bottom;  // plot area in pixels
  double t0, t1, y0, y1;         // data range
  double x(double t) const { return left + (t - t0) / (t1 - t0) * (right - left); }
  double y(double a) const { return bottom - (a - y0) / (y1 - y0) * (bottom - top); }
};

}  // namespace

double tick_step(double lo, double hi, int count) {
  const double raw = (hi - lo) / std::max(1, count);
  if (!(raw > 0)) return 1.0;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * decade >= raw) return m * decade;
  return 10.0 * decade;
}

io::Image render_angle_plot(std::span<const double> t, std::span<const double> x, const HeadlineAngle& h,
                            const AnglePlotSettings& cfg) {
  if (t.size() != x.size()) throw Error("angle plot: times and angles differ in length");
  if (t.empty()) throw Error("angle plot: the angle series is empty");
  if (cfg.width_px < 200 || cfg.height_px < 150 || cfg.width_px > 8000 || cfg.height_px > 8000)
    throw ParameterError("angle plot size", fmt::format("{} x {} pixels: expected 200 to 8000 wide, 150 to 8000 high", cfg.width_px, cfg.height_px));
  io::Image img(cfg.width_px, cfg.height_px);
  const int scale = std::max(1, cfg.height_px / 350);
  const int line = 10 * scale;
  Axes a{};
  a.left = 11 * 6 * scale;
  a.right = cfg.width_px - 3 * line;
  a.top = 4 * line;
  a.bottom = cfg.height_px - 4 * line;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  double y_lo = std::min(*lo, h.stats.mean - h.stats.stderr_mean), y_hi = std::max(*hi, h.stats.mean + h.stats.stderr_mean);
  const double pad = std::max(0.05 * (y_hi - y_lo), 0.5);
  a.t0 = std::min(0.0, t.front());
  a.t1 = t.back() > a.t0 ? t.back() : a.t0 + 1.0;
  const double ystep = tick_step(y_lo - pad, y_hi + pad);
  a.y0 = std::floor((y_lo - pad) / ystep) * ystep;
  a.y1 = std::ceil((y_hi + pad) / ystep) * ystep;

  // the window, then the mean +- s.e. band inside it
  io::fill_rect(img, static_cast<int>(a.x(h.from_s)), a.top, static_cast<int>(a.x(h.to_s)), a.bottom, window_fill);
  const int band_top = static_cast<int>(a.y(h.stats.mean + h.stats.stderr_mean));
  const int band_bottom = static_cast<int>(a.y(h.stats.mean - h.stats.stderr_mean));
  io::fill_rect(img, static_cast<int>(a.x(h.from_s)), std::min(band_top, band_bottom - 2), static_cast<int>(a.x(h.to_s)),
                std::max(band_bottom, band_top + 2), band_fill);
  // grid and tick labels
  for (double v = a.y0; v <= a.y1 + 1e-9 * ystep; v += ystep) {
    const int py = static_cast<int>(std::lround(a.y(v)));
    io::draw_line(img, a.left, py, a.right, py, 1, grid);
    const std::string label = fmt::format("{:g}", std::abs(v) < 1e-9 * ystep ? 0.0 : v);
    io::draw_text(img, a.left - io::text_width(label, scale) - 2 * scale, py - 3 * scale, label, scale, black);
  }
  const double tstep = tick_step(a.t0, a.t1, 8);
  for (double v = std::ceil(a.t0 / tstep) * tstep; v <= a.t1 + 1e-9 * tstep; v += tstep) {
    const int px = static_cast<int>(std::lround(a.x(v)));
    io::draw_line(img, px, a.top, px, a.bottom, 1, grid);
    const std::string label = fmt::format("{:g}", std::abs(v) < 1e-9 * tstep ? 0.0 : v);
    io::draw_text(img, px - io::text_width(label, scale) / 2, a.bottom + 2 * scale, label, scale, black);
  }
  if (std::isfinite(h.first_avalanche_s)) {
    const int px = static_cast<int>(std::lround(a.x(h.first_avalanche_s)));
    for (int py = a.top; py < a.bottom; py += 6 * scale) io::draw_line(img, px, py, px, py + 3 * scale, 1, avalanche_line);
  }
  io::draw_line(img, a.x(h.from_s), a.y(h.stats.mean), a.x(h.to_s), a.y(h.stats.mean), 2, mean_line);
  for (std::size_t k = 1; k < t.size(); ++k) io::draw_line(img, a.x(t[k - 1]), a.y(x[k - 1]), a.x(t[k]), a.y(x[k]), 1.5, series_line);
  if (t.size() < 60)
    for (std::size_t k = 0; k < t.size(); ++k) io::fill_disc(img, a.x(t[k]), a.y(x[k]), 1.5 * scale, series_line);
  io::draw_line(img, a.left, a.top, a.left, a.bottom, 1.5, black);
  io::draw_line(img, a.left, a.bottom, a.right, a.bottom, 1.5, black);

  // titles and legend
  const std::string state = h.rule == WindowRule::insufficient_data ? "INSUFFICIENT DATA" : h.steady ? "steady" : "NOT steady";
  const std::string head = fmt::format("{}dynamic angle of repose {:.2f} {} {:.2f}{} ({} samples, {:.3g} to {:.3g} s, {})",
                                       cfg.title.empty() ? "" : cfg.title + ": ", h.stats.mean, io::plus_minus_sign,
                                       h.stats.stderr_mean, io::degree_sign, h.stats.samples, h.from_s, h.to_s, state);
  io::draw_text(img, a.left, line / 2, head, scale, black);
  const int ly = line / 2 + line + line / 2;
  int lx = a.left;
  auto legend = [&](io::Rgb colour, const std::string& text, bool dashed = false) {
    if (dashed) {
      for (int k = 0; k < 3; ++k) io::draw_line(img, lx + 6 * k * scale, ly + 3 * scale, lx + (6 * k + 3) * scale, ly + 3 * scale, 2, colour);
    } else {
      io::fill_rect(img, lx, ly, lx + 14 * scale, ly + 6 * scale, colour);
    }
    lx += 18 * scale;
    lx += io::draw_text(img, lx, ly, text, scale, black) + 10 * scale;
  };
  legend(window_fill, "averaged window (" + std::string(to_string(h.rule)) + ")");
  legend(band_fill, "mean +- s.e.");
  legend(mean_line, "mean");
  if (std::isfinite(h.first_avalanche_s)) legend(avalanche_line, "first avalanche", true);
  const std::string xlabel = "time since the rotation started (s)";
  io::draw_text(img, (a.left + a.right - io::text_width(xlabel, scale)) / 2, a.bottom + line + 4 * scale, xlabel, scale, black);
  io::draw_text(img, 2 * scale, a.top - line - 2 * scale, std::string("line-fit angle (") + io::degree_sign + ")", scale, black);
  return img;
}

void write_angle_plot_png(const std::filesystem::path& path, std::span<const double> t, std::span<const double> x,
                          const HeadlineAngle& h, const AnglePlotSettings& cfg) {
  io::write_png(path, render_angle_plot(t, x, h, cfg));
}

}  // namespace grancal::analysis
