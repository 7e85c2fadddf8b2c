#include "grancal/analysis/image.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

#include "grancal/analysis/flow_output.hpp"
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
}

int text_scale(const io::Image& img) { return std::max(1, img.height() / 420); }

// Case and time on the first line, speed, sense and view on the second (top margin);
// the angle at the bottom, the scale bar at the bottom left.
void draw_labels(io::Image& img, const Canvas& c, const io::Snapshot& s, const DrumFrame& frame, const AngleMeasurement* angle,
                 const ImageLabels& labels) {
  const int scale = text_scale(img), line = 10 * scale, x = c.margin / 4;
  std::string first = labels.title.empty() ? std::string() : labels.title + "   ";
  first += fmt::format("t = {:.3f} s", s.time);
  io::draw_text(img, x, c.margin / 8, first, scale, black);
  std::string second;
  if (std::isfinite(labels.rpm)) second = fmt::format("{:.4g} rpm", std::abs(labels.rpm));
  if (labels.rotation_sense != 0) second += (second.empty() ? "" : ", ") + rotation_sense_in_view(labels.rotation_sense);
  second += (second.empty() ? "" : "; ") + view_side(frame);
  io::draw_text(img, x, c.margin / 8 + line, second, scale, black);
  std::string angle_line = labels.angle_text;
  if (angle_line.empty() && angle != nullptr)
    angle_line = fmt::format("line-fit angle of this snapshot {:.2f}{}", angle->angle_deg, io::degree_sign);
  if (!angle_line.empty()) io::draw_text(img, x, img.height() - c.margin / 8 - 8 * scale, angle_line, scale, {170, 0, 0});
  // scale bar, bottom left of the drum
  const double length = scale_bar_length(frame.radius());
  const int bx0 = x, bx1 = x + static_cast<int>(std::lround(length * c.scale));
  const int by = img.height() - c.margin / 8 - 8 * scale - line - 2 * scale;
  io::fill_rect(img, bx0, by, bx1, by + scale + 1, black);
  io::fill_rect(img, bx0, by - 3 * scale, bx0 + scale, by + scale + 1, black);
  io::fill_rect(img, bx1 - scale, by - 3 * scale, bx1, by + scale + 1, black);
  io::draw_text(img, bx1 + 3 * scale, by - 3 * scale, fmt::format("{:g} mm", length * 1e3), scale, black);
}

void draw_type_legend(io::Image& img, const Canvas& c, int first_type, bool has_other) {
  const int scale = text_scale(img), line = 10 * scale;
  const int x = img.width() - c.margin / 4 - io::text_width("type 00 ", scale) - 8 * scale, y = c.margin / 8;
  io::fill_rect(img, x, y, x + 6 * scale, y + 6 * scale, type_a);
  io::draw_text(img, x + 8 * scale, y, fmt::format("type {}", first_type), scale, black);
  if (!has_other) return;
  io::fill_rect(img, x, y + line, x + 6 * scale, y + line + 6 * scale, type_b);
  io::draw_text(img, x + 8 * scale, y + line, "others", scale, black);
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
  if (cfg.colour_by == ColourBy::type) {
    const int first_type = s.type.empty() ? 1 : *std::min_element(s.type.begin(), s.type.end());
    const bool other = std::any_of(s.type.begin(), s.type.end(), [&](int t) { return t != first_type; });
    draw_type_legend(img, c, first_type, other);
  }
  draw_labels(img, c, s, frame, angle, cfg.labels);
  return img;
}

std::string rotation_sense_in_view(int sense) {
  if (sense == 0) return "rotation sense unknown";
  return sense > 0 ? "turning clockwise in this view" : "turning anticlockwise in this view";
}

std::string view_side(const DrumFrame& frame) {
  const std::string along = direction_name(frame.axis());
  const std::string from = direction_name(frame.axis() * -1.0);
  return fmt::format("seen from {}, looking along {}", from, along);
}

double scale_bar_length(double radius) {
  const double target = 0.25 * radius;
  const double decade = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * decade <= target) return m * decade;
  return decade;
}

void write_cross_section_png(const std::filesystem::path& path, const io::Snapshot& s, const DrumFrame& frame,
                             const AngleMeasurement* angle, const ImageSettings& cfg) {
  io::write_png(path, render_cross_section(s, frame, angle, cfg));
}

}  // namespace grancal::analysis
