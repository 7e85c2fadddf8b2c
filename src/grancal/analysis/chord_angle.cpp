#include "grancal/analysis/chord_angle.hpp"

#include <cmath>
#include <fmt/format.h>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::analysis {

double chord_end_height(const SurfaceProfile& p, double u, double window) {
  double n = 0, su = 0, sv = 0, suu = 0, suv = 0;
  for (std::size_t k = 0; k < p.u.size(); ++k) {
    const double x = p.u[k] - u;
    if (std::abs(x) > window) continue;
    n += 1, su += x, sv += p.v[k], suu += x * x, suv += x * p.v[k];
  }
  const double det = n * suu - su * su;
  if (n < 3 || !(det > 0)) return surface_height(p, u);
  const double slope = (n * suv - su * sv) / det;
  return (sv - slope * su) / n;  // the line's value at x = 0, i.e. at u
}

double chord_angle_deg(const SurfaceProfile& p, double drum_radius, double half_width_radii, double end_window_radii) {
  require_positive("drum radius", drum_radius);
  require_positive("chord half width (drum radii)", half_width_radii);
  const double h = half_width_radii * drum_radius;
  if (p.u.size() < 2 || p.u.front() > -h || p.u.back() < h)
    throw Error(fmt::format("chord angle: the surface does not reach both chord ends at u = +-{:.4g}", h));
  require_non_negative("chord end window (drum radii)", end_window_radii);
  const double w = end_window_radii * drum_radius;
  const double rise = chord_end_height(p, h, w) - chord_end_height(p, -h, w);
  return std::atan(std::abs(rise) / (2 * h)) * 180 / pi;
}

}  // namespace grancal::analysis
