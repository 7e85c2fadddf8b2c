#include "grancal/photo/drum_circle.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::photo {

namespace {

constexpr int rays = 360;

double sample(const cv::Mat& f, double x, double y) {  // bilinear, clamped; f is CV_32F
  x = std::clamp(x, 0.0, f.cols - 1.001);
  y = std::clamp(y, 0.0, f.rows - 1.001);
  const int i = static_cast<int>(x), j = static_cast<int>(y);
  const double a = x - i, b = y - j;
  return (1 - a) * (1 - b) * f.at<float>(j, i) + a * (1 - b) * f.at<float>(j, i + 1) +
         (1 - a) * b * f.at<float>(j + 1, i) + a * b * f.at<float>(j + 1, i + 1);
}

bool inside(const cv::Mat& f, double x, double y) { return x >= 0 && y >= 0 && x <= f.cols - 1 && y <= f.rows - 1; }

// |dI/drho| by a central difference of +-1 px along the ray at angle t.
double radial_gradient(const cv::Mat& f, double cx, double cy, double t, double rho) {
  const double c = std::cos(t), s = std::sin(t);
  return std::abs(sample(f, cx + (rho + 1) * c, cy + (rho + 1) * s) - sample(f, cx + (rho - 1) * c, cy + (rho - 1) * s)) / 2;
}

struct Profile {
  double lo = 0;
  std::vector<double> g;  // mean |dI/drho| at rho = lo + k (k px)
};

Profile radial_profile(const cv::Mat& f, const Circle& c) {
  Profile p;
  p.lo = std::floor(0.6 * c.r);
  const int n = static_cast<int>(std::ceil(1.15 * c.r - p.lo));
  p.g.assign(static_cast<std::size_t>(std::max(n, 0)), 0.0);
  for (int k = 0; k < n; ++k) {
    double sum = 0;
    int count = 0;
    for (int a = 0; a < rays; ++a) {
      const double t = 2 * pi * a / rays, rho = p.lo + k;
      if (!inside(f, c.x + (rho + 1) * std::cos(t), c.y + (rho + 1) * std::sin(t))) continue;
      sum += radial_gradient(f, c.x, c.y, t, rho);
      ++count;
    }
    p.g[static_cast<std::size_t>(k)] = count > rays / 2 ? sum / count : 0.0;
  }
  return p;
}

// The innermost sharp peak (radius in px) of the profile, or NaN.
double innermost_edge(const Profile& p, double min_contrast, double* strength) {
  if (p.g.size() < 5) return NAN;
  std::vector<double> sorted = p.g;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  const double top = *std::max_element(p.g.begin(), p.g.end());
  if (!(top > min_contrast * median) || !(top > 1.0)) return NAN;
  for (std::size_t k = 1; k + 1 < p.g.size(); ++k) {
    if (p.g[k] >= 0.5 * top && p.g[k] >= p.g[k - 1] && p.g[k] >= p.g[k + 1]) {
      *strength = p.g[k];
      return p.lo + static_cast<double>(k);
    }
  }
  return NAN;
}

// Kasa fit: x^2 + y^2 + D x + E y + F = 0 in least squares.
Circle fit_circle(const std::vector<cv::Point2d>& pts) {
  cv::Mat A(static_cast<int>(pts.size()), 3, CV_64F), b(static_cast<int>(pts.size()), 1, CV_64F);
  for (int i = 0; i < A.rows; ++i) {
    const cv::Point2d& q = pts[static_cast<std::size_t>(i)];
    A.at<double>(i, 0) = q.x;
    A.at<double>(i, 1) = q.y;
    A.at<double>(i, 2) = 1;
    b.at<double>(i) = -(q.x * q.x + q.y * q.y);
  }
  cv::Mat sol;
  cv::solve(A, b, sol, cv::DECOMP_SVD);
  const double D = sol.at<double>(0), E = sol.at<double>(1), F = sol.at<double>(2);
  Circle c{-D / 2, -E / 2, 0};
  c.r = std::sqrt(std::max(0.0, c.x * c.x + c.y * c.y - F));
  return c;
}

// Edge points near radius rho0 on every ray whose edge is strong enough.
std::vector<cv::Point2d> edge_points(const cv::Mat& f, const Circle& c, double rho0, double min_gradient) {
  std::vector<cv::Point2d> pts;
  for (int a = 0; a < rays; ++a) {
    const double t = 2 * pi * a / rays, co = std::cos(t), si = std::sin(t);
    double best = 0, best_rho = 0;
    std::array<double, 3> around{};
    for (double rho = rho0 - 4; rho <= rho0 + 4; rho += 1) {
      if (!inside(f, c.x + (rho + 2) * co, c.y + (rho + 2) * si) || rho < 2) continue;
      const double g = radial_gradient(f, c.x, c.y, t, rho);
      if (g > best) {
        best = g;
        best_rho = rho;
        around = {radial_gradient(f, c.x, c.y, t, rho - 1), g, radial_gradient(f, c.x, c.y, t, rho + 1)};
      }
    }
    if (best < min_gradient) continue;
    const double den = around[0] - 2 * around[1] + around[2];
    const double shift = den < 0 ? std::clamp(0.5 * (around[0] - around[2]) / den, -0.5, 0.5) : 0.0;
    pts.emplace_back(c.x + (best_rho + shift) * co, c.y + (best_rho + shift) * si);
  }
  return pts;
}

}  // namespace

CircleFit find_drum_circle(const cv::Mat& gray, const CircleSettings& s) {
  if (gray.empty() || gray.type() != CV_8UC1) throw Error("drum circle: an 8-bit grey image is expected");
  const int shorter = std::min(gray.cols, gray.rows);
  const double sigma = std::max(1.0, shorter / 400.0);
  cv::Mat blurred;
  cv::GaussianBlur(gray, blurred, cv::Size(), sigma);
  std::vector<cv::Vec3f> candidates;
  cv::HoughCircles(blurred, candidates, cv::HOUGH_GRADIENT, 1.0, shorter / 8.0, 100, 30,
                   static_cast<int>(s.min_radius_fraction * shorter), static_cast<int>(s.max_radius_fraction * shorter));
  if (candidates.empty()) throw Error("no drum circle found (no circular edge in the image)");
  cv::Mat f;
  blurred.convertTo(f, CV_32F);

  CircleFit best;
  double best_score = -1;
  const std::size_t tried = std::min<std::size_t>(candidates.size(), 8);
  for (std::size_t k = 0; k < tried; ++k) {
    Circle c{candidates[k][0], candidates[k][1], candidates[k][2]};
    double strength = 0;
    const double rho0 = innermost_edge(radial_profile(f, c), s.min_peak_contrast, &strength);
    if (!std::isfinite(rho0)) continue;
    std::vector<cv::Point2d> pts = edge_points(f, c, rho0, 0.5 * strength);
    if (static_cast<double>(pts.size()) < rays * s.min_support) continue;
    Circle fit = fit_circle(pts);
    for (double tolerance : {4.0, 2.0, 1.5}) {
      std::vector<cv::Point2d> kept;
      for (const auto& q : pts)
        if (std::abs(std::hypot(q.x - fit.x, q.y - fit.y) - fit.r) < tolerance) kept.push_back(q);
      if (static_cast<double>(kept.size()) < rays * s.min_support) break;
      pts = std::move(kept);
      fit = fit_circle(pts);
    }
    const double support = static_cast<double>(pts.size()) / rays;
    if (support < s.min_support) continue;
    double r2 = 0;
    for (const auto& q : pts) r2 += std::pow(std::hypot(q.x - fit.x, q.y - fit.y) - fit.r, 2);
    const double score = support * strength;
    if (score > best_score) {
      best_score = score;
      best = {fit, support, std::sqrt(r2 / static_cast<double>(pts.size()))};
    }
  }
  if (best_score < 0)
    throw Error(fmt::format("no drum circle found ({} circular candidates, none with a sharp edge on {:.0f}% of its "
                            "circumference)",
                            candidates.size(), 100 * s.min_support));
  return best;
}

}  // namespace grancal::photo
