#include "grancal/photo/surface.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "grancal/core/error.hpp"

namespace grancal::photo {

namespace {

double sample(const cv::Mat& f, cv::Point2d p) {  // bilinear, clamped, CV_32F
  const double x = std::clamp(p.x, 0.0, f.cols - 1.001), y = std::clamp(p.y, 0.0, f.rows - 1.001);
  const int i = static_cast<int>(x), j = static_cast<int>(y);
  const double a = x - i, b = y - j;
  return (1 - a) * (1 - b) * f.at<float>(j, i) + a * (1 - b) * f.at<float>(j, i + 1) +
         (1 - a) * b * f.at<float>(j + 1, i) + a * b * f.at<float>(j + 1, i + 1);
}

bool mask_at(const cv::Mat& m, cv::Point2d p) {
  const int x = static_cast<int>(std::lround(p.x)), y = static_cast<int>(std::lround(p.y));
  if (x < 0 || y < 0 || x >= m.cols || y >= m.rows) return false;
  return m.at<std::uint8_t>(y, x) != 0;
}

}  // namespace

cv::Point2d image_point(const Circle& c, double roll_deg, double u, double v) {
  return cv::Point2d(c.x, c.y) + u * horizontal_in_image(roll_deg) + v * up_in_image(roll_deg);
}

PhotoSurface extract_surface(const BedRegion& bed, const Circle& c, double roll_deg, double rim_margin_fraction,
                             double sigma, std::size_t min_points) {
  const double inner = c.r * (1 - rim_margin_fraction), step = 0.5, edge_px = 2.0;
  const double window = std::max(2.0, 3 * sigma);
  PhotoSurface out;
  out.profile.cell_size = 1.0;
  const int columns = static_cast<int>(std::floor(inner));
  for (int k = -columns; k <= columns; ++k) {
    const double u = k, half = std::sqrt(std::max(0.0, inner * inner - u * u));
    if (half < 2 * edge_px) continue;
    auto at = [&](double v) { return image_point(c, roll_deg, u, v); };
    double v = half - edge_px;
    if (mask_at(bed.mask, at(v))) continue;  // bed up to the wall: the wall bounds it, no surface
    for (; v > -half && !mask_at(bed.mask, at(v)); v -= step) {
    }
    if (v <= -half) continue;  // no bed in this column
    // steepest rise of the signal going down: max of S(v - 1) - S(v + 1) over the window
    double best = -1e300, best_v = v;
    auto rise = [&](double w) { return sample(bed.signal, at(w - 1)) - sample(bed.signal, at(w + 1)); };
    for (double w = v + window; w >= v - window; w -= step) {
      const double r = rise(w);
      if (r > best) best = r, best_v = w;
    }
    const double a = rise(best_v + step), b = best, d = rise(best_v - step);
    const double den = a - 2 * b + d;
    const double shift = den < 0 ? std::clamp(0.5 * (a - d) / den, -0.5, 0.5) * step : 0.0;
    const double vs = best_v - shift;  // parabola vertex (w decreasing in the scan)
    if (u * u + vs * vs > (inner - edge_px) * (inner - edge_px)) continue;
    out.profile.u.push_back(u);
    out.profile.v.push_back(vs);
    out.image_points.push_back(at(vs));
  }
  if (out.profile.u.size() < min_points)
    throw Error(fmt::format("no surface found: only {} image columns hold a bed surface (need {})", out.profile.u.size(),
                            min_points));
  return out;
}

}  // namespace grancal::photo
