#include "grancal/analysis/image.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "grancal/core/error.hpp"

namespace grancal::analysis {

namespace {

constexpr io::Rgb black{0, 0, 0}, grey{90, 90, 90}, type_a{40, 90, 200}, type_b{230, 160, 30};

struct Canvas {
  int margin, bar_width;
  double scale;  // pixels per metre
  double cx, cy;
  double x(double u) const { return cx + u * scale; }
  double y(double v) const { return cy - v * scale; }
};

double max_speed(const io::Snapshot& s) {
  double m = 0;
  for (const Vec3& v : s.velocity) m = std::max(m, norm(v));
  return m;
}

void draw_particles(io::Image& img, const Canvas& c, const io::Snapshot& s, const DrumFrame& frame,
                    const ImageSettings& cfg, double vmax) {
  std::vector<std::size_t> order(s.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::vector<double> depth(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) depth[i] = frame.project(s.position[i]).s;
  // u to the right and v up is the view along +axis, from the -axis side: the particles
  // nearest the viewer (smallest s) are drawn last.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth[a] > depth[b]; });
  const int first_type = s.type.empty() ? 1 : *std::min_element(s.type.begin(), s.type.end());
  for (std::size_t i : order) {
    const PlanePoint q = frame.project(s.position[i]);
    const io::Rgb colour = cfg.colour_by == ColourBy::type
                               ? (s.type[i] == first_type ? type_a : type_b)
                               : io::colour_map(vmax > 0 ? norm(s.velocity[i]) / vmax : 0.0);
    io::fill_disc(img, c.x(q.u), c.y(q.v), s.radius[i] * c.scale, colour);
  }
}

void draw_surface(io::Image& img, const Canvas& c, const DrumFrame& frame, const AngleMeasurement& a) {
  const double R = frame.radius();
  // The fitted line between its intersections with the drum circle (or the central part).
  const double k = a.fit.slope, b = a.fit.intercept;
  const double A = 1 + k * k, B = 2 * k * b, C = b * b - R * R, disc = B * B - 4 * A * C;
  double u0 = a.u_from, u1 = a.u_to;
  if (disc > 0) {
    u0 = (-B - std::sqrt(disc)) / (2 * A);
    u1 = (-B + std::sqrt(disc)) / (2 * A);
  }
  io::draw_line(img, c.x(u0), c.y(b + k * u0), c.x(u1), c.y(b + k * u1), 3, black);
  io::draw_line(img, c.x(a.u_from), c.y(b + k * a.u_from), c.x(a.u_to), c.y(b + k * a.u_to), 5, {200, 0, 0});
  const int scale = std::max(2, img.height() / 250);
  const std::string label = fmt::format("{:.2f}{}", a.angle_deg, io::degree_sign);
  io::draw_text(img, c.margin, c.margin / 4, label, scale, black);
}

void draw_colour_bar(io::Image& img, const Canvas& c, double vmax) {
  const int x0 = img.width() - c.bar_width + c.bar_width / 4, x1 = x0 + c.bar_width / 4;
  const int y_top = c.margin, y_bottom = img.height() - c.margin;
  for (int y = y_top; y <= y_bottom; ++y) {
    const double t = static_cast<double>(y_bottom - y) / std::max(1, y_bottom - y_top);
    io::fill_rect(img, x0, y, x1, y, io::colour_map(t));
  }
  const int scale = std::max(1, img.height() / 400);
  io::draw_text(img, x0 - 2 * scale, y_top - 9 * scale, fmt::format("{:.3g}", vmax), scale, black);
  io::draw_text(img, x0, y_bottom + 2 * scale, "0", scale, black);
  io::draw_text(img, x0 - 2 * scale, y_bottom + 11 * scale, "m/s", scale, black);
}

}  // namespace

io::Image render_cross_section(const io::Snapshot& s, const DrumFrame& frame, const AngleMeasurement* angle,
                               const ImageSettings& cfg) {
  if (cfg.size_px < 50 || cfg.size_px > 8000) throw ParameterError("image size_px", cfg.size_px, "50 to 8000 pixels");
  if (s.empty()) throw Error("image: the snapshot holds no particles");
  Canvas c{};
  c.margin = cfg.size_px / 10;
  c.bar_width = cfg.colour_by == ColourBy::speed ? cfg.size_px / 6 : 0;
  c.scale = cfg.size_px / (2 * frame.radius());
  c.cx = c.margin + cfg.size_px / 2.0;
  c.cy = c.margin + cfg.size_px / 2.0;
  io::Image img(cfg.size_px + 2 * c.margin + c.bar_width, cfg.size_px + 2 * c.margin);
  io::fill_disc(img, c.cx, c.cy, frame.radius() * c.scale, {245, 245, 245});
  const double vmax = cfg.speed_max > 0 ? cfg.speed_max : max_speed(s);
  draw_particles(img, c, s, frame, cfg, vmax);
  io::draw_circle(img, c.cx, c.cy, frame.radius() * c.scale, 3, grey);
  if (angle != nullptr) draw_surface(img, c, frame, *angle);
  if (cfg.colour_by == ColourBy::speed) draw_colour_bar(img, c, vmax);
  return img;
}

void write_cross_section_png(const std::filesystem::path& path, const io::Snapshot& s, const DrumFrame& frame,
                             const AngleMeasurement* angle, const ImageSettings& cfg) {
  io::write_png(path, render_cross_section(s, frame, angle, cfg));
}

}  // namespace grancal::analysis
