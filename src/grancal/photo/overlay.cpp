#include "grancal/photo/overlay.hpp"

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string_view>

#include "grancal/analysis/chord_angle.hpp"
#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"

namespace grancal::photo {

namespace {

cv::Point px(cv::Point2d p) { return {static_cast<int>(std::lround(p.x * 16)), static_cast<int>(std::lround(p.y * 16))}; }

}  // namespace

cv::Mat render_overlay(const cv::Mat& bgr, const PhotoMeasurement& m, double roll_deg) {
  cv::Mat out;
  if (m.scale < 1.0) cv::resize(bgr, out, cv::Size(), m.scale, m.scale, cv::INTER_AREA);
  else out = bgr.clone();
  if (out.channels() == 1) cv::cvtColor(out, out, cv::COLOR_GRAY2BGR);
  const double s = m.scale;
  if (!m.bed_mask.empty() && m.bed_mask.size() == out.size()) {
    cv::Mat tint(out.size(), out.type(), cv::Scalar(255, 80, 0));
    cv::Mat blended;
    cv::addWeighted(out, 0.65, tint, 0.35, 0, blended);
    blended.copyTo(out, m.bed_mask);
  }
  const int thick = std::max(1, static_cast<int>(std::lround(out.cols / 500.0)));
  const Circle c{m.drum.x * s, m.drum.y * s, m.drum.r * s};
  cv::circle(out, px({c.x, c.y}), static_cast<int>(std::lround(c.r * 16)), cv::Scalar(0, 220, 0), thick, cv::LINE_AA, 4);
  cv::drawMarker(out, cv::Point(static_cast<int>(c.x), static_cast<int>(c.y)), cv::Scalar(0, 220, 0), cv::MARKER_CROSS,
                 8 * thick, thick);
  for (std::size_t k = 0; k < m.surface.u.size(); ++k) {
    const bool used = m.surface.u[k] >= m.angle.u_from && m.surface.u[k] <= m.angle.u_to;
    cv::circle(out, px(m.surface_points[k] * s), 16 * thick, used ? cv::Scalar(0, 230, 255) : cv::Scalar(160, 160, 160),
               cv::FILLED, cv::LINE_AA, 4);
  }
  auto on_line = [&](double u) {
    return image_point(c, roll_deg, u * s, (m.angle.fit.intercept + m.angle.fit.slope * u) * s);
  };
  cv::line(out, px(on_line(m.angle.u_from)), px(on_line(m.angle.u_to)), cv::Scalar(0, 0, 255), 2 * thick, cv::LINE_AA, 4);
  const double h = analysis::chord_half_width_radii * m.drum.r;
  for (double u : {-h, h}) {
    const cv::Point2d p = image_point(c, roll_deg, u * s, analysis::surface_height(m.surface, u) * s);
    cv::drawMarker(out, cv::Point(static_cast<int>(p.x), static_cast<int>(p.y)), cv::Scalar(255, 0, 255),
                   cv::MARKER_TILTED_CROSS, 10 * thick, thick);
  }
  const double font = std::max(0.5, out.cols / 1200.0);
  const std::string lines[] = {
      fmt::format("angle {:.2f} deg (high side {})", m.angle.angle_deg, m.high_side),
      fmt::format("chord angle {:.2f} deg, fill {:.1f}%", m.chord_angle_deg, 100 * m.fill_fraction)};
  int y = static_cast<int>(30 * font);
  for (const std::string& t : lines) {
    cv::putText(out, t, cv::Point(10, y), cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(0, 0, 0), 4 * thick, cv::LINE_AA);
    cv::putText(out, t, cv::Point(10, y), cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(255, 255, 255), thick, cv::LINE_AA);
    y += static_cast<int>(32 * font);
  }
  return out;
}

void write_overlay_png(const std::filesystem::path& path, const cv::Mat& bgr, const PhotoMeasurement& m, double roll_deg) {
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", render_overlay(bgr, m, roll_deg), png)) throw Error("cannot encode the overlay as PNG");
  write_file_atomically(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace grancal::photo
