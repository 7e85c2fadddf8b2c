#include "grancal/analysis/angle.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <fmt/format.h>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::analysis {

namespace {

double degrees(double radians) { return radians * 180.0 / pi; }

struct Sums {
  double n = 0, u = 0, v = 0, uu = 0, uv = 0;
};

Sums sums_between(const SurfaceProfile& p, double u_from, double u_to) {
  Sums s;
  for (std::size_t k = 0; k < p.u.size(); ++k) {
    if (p.u[k] < u_from || p.u[k] > u_to) continue;
    s.n += 1;
    s.u += p.u[k];
    s.v += p.v[k];
    s.uu += p.u[k] * p.u[k];
    s.uv += p.u[k] * p.v[k];
  }
  return s;
}

// Curvature of the least-squares parabola, centred on u0 for conditioning.
double parabola_curvature(const SurfaceProfile& p, double u_from, double u_to) {
  const double u0 = 0.5 * (u_from + u_to);
  double m[3][4] = {};  // normal equations [sum x^(i+j) | sum x^i y]
  for (std::size_t k = 0; k < p.u.size(); ++k) {
    if (p.u[k] < u_from || p.u[k] > u_to) continue;
    const double x = p.u[k] - u0, pw[5] = {1, x, x * x, x * x * x, x * x * x * x};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) m[i][j] += pw[i + j];
      m[i][3] += pw[i] * p.v[k];
    }
  }
  for (int c = 0; c < 3; ++c) {  // Gauss-Jordan without pivoting: the matrix is SPD
    if (std::abs(m[c][c]) < 1e-300) return 0.0;
    for (int r = 0; r < 3; ++r) {
      if (r == c) continue;
      const double f = m[r][c] / m[c][c];
      for (int k = c; k < 4; ++k) m[r][k] -= f * m[c][k];
    }
  }
  const double c1 = m[1][3] / m[1][1], c2 = m[2][3] / m[2][2];
  return 2 * c2 / std::pow(1 + c1 * c1, 1.5);  // kappa = y'' / (1 + y'^2)^(3/2) at u0
}

struct Chord {
  double from = 0, to = 0;  // u of the two points where the line meets the circle
};

// The line v = a + b u meets u^2 + v^2 = R^2 where (1 + b^2) u^2 + 2 a b u + a^2 - R^2 = 0.
std::optional<Chord> chord_of_line(const LineFit& line, double radius) {
  const double a = line.intercept, b = line.slope;
  const double qa = 1 + b * b, qb = 2 * a * b, qc = a * a - radius * radius;
  const double disc = qb * qb - 4 * qa * qc;
  if (!(disc > 0)) return std::nullopt;
  const double root = std::sqrt(disc);
  return Chord{(-qb - root) / (2 * qa), (-qb + root) / (2 * qa)};
}

constexpr int max_chord_iterations = 20;

}  // namespace

LineFit fit_line(const SurfaceProfile& p, double u_from, double u_to, std::size_t min_points) {
  const Sums s = sums_between(p, u_from, u_to);
  const double det = s.n * s.uu - s.u * s.u;
  if (s.n < static_cast<double>(min_points) || !(det > 0)) {
    throw Error(fmt::format("surface fit: only {} surface points between u = {:.4g} and {:.4g} m (need {})", s.n, u_from,
                            u_to, min_points));
  }
  LineFit f;
  f.slope = (s.n * s.uv - s.u * s.v) / det;  // ordinary least squares
  f.intercept = (s.v - f.slope * s.u) / s.n;
  f.points = static_cast<std::size_t>(s.n);
  double r2 = 0;
  for (std::size_t k = 0; k < p.u.size(); ++k) {
    if (p.u[k] < u_from || p.u[k] > u_to) continue;
    const double r = p.v[k] - (f.intercept + f.slope * p.u[k]);
    r2 += r * r;
  }
  f.rms = std::sqrt(r2 / s.n);
  return f;
}

AngleMeasurement measure_angle(const SurfaceProfile& p, double drum_radius, const AngleSettings& settings) {
  if (!valid_exclude_wall_fraction(settings.exclude_wall_fraction)) {
    throw ParameterError("exclude_wall_fraction", settings.exclude_wall_fraction, "a share in [0, 0.45] at each wall");
  }
  if (p.u.size() < 3) throw Error("surface fit: the surface profile holds fewer than 3 points");
  if (!(drum_radius > 0)) throw ParameterError("drum_radius", drum_radius, "a radius > 0");
  const double f = settings.exclude_wall_fraction;
  AngleMeasurement m;
  // Start from the measured surface's extent, then take the central part of the chord that
  // the fitted line cuts from the drum circle (angle.hpp) until the part stops moving.
  m.u_from = p.u.front() + f * (p.u.back() - p.u.front());
  m.u_to = p.u.back() - f * (p.u.back() - p.u.front());
  m.fit = fit_line(p, m.u_from, m.u_to);
  for (int iteration = 0; iteration < max_chord_iterations; ++iteration) {
    const auto chord = chord_of_line(m.fit, drum_radius);
    if (!chord) break;  // the line misses the drum: keep the surface's extent
    const double length = chord->to - chord->from;
    const double from = std::max(p.u.front(), chord->from + f * length);
    const double to = std::min(p.u.back(), chord->to - f * length);
    if (!(to > from) || (from == m.u_from && to == m.u_to)) break;
    const Sums s = sums_between(p, from, to);
    if (s.n < 3) break;
    m.u_from = from, m.u_to = to;
    const LineFit refit = fit_line(p, from, to);
    const bool settled = refit.points == m.fit.points && std::abs(refit.slope - m.fit.slope) <= 1e-12 * (1 + std::abs(m.fit.slope));
    m.fit = refit;
    if (settled) break;
  }
  m.angle_deg = degrees(std::atan(std::abs(m.fit.slope)));
  m.high_side = m.fit.slope >= 0 ? 1 : -1;

  // Thirds of the central part. A coarse bed (few columns) may leave a third with fewer
  // than 2 points; then that angle falls back to the main fit rather than failing.
  const double third = (m.u_to - m.u_from) / 3;
  auto third_angle = [&](double from, double to) {
    const Sums s = sums_between(p, from, to);
    if (s.n < 2) return m.angle_deg;
    return degrees(std::atan(std::abs(fit_line(p, from, to, 2).slope)));
  };
  const double low_third = third_angle(m.u_from, m.u_from + third);
  const double high_third = third_angle(m.u_to - third, m.u_to);
  m.middle_deg = third_angle(m.u_from + third, m.u_to - third);
  m.upper_deg = m.high_side > 0 ? high_third : low_third;
  m.lower_deg = m.high_side > 0 ? low_third : high_third;
  m.upper_lower_mean_deg = 0.5 * (m.upper_deg + m.lower_deg);
  m.s_shape_deg = m.middle_deg - m.upper_lower_mean_deg;
  m.curvature = parabola_curvature(p, m.u_from, m.u_to);
  m.curvature_normalized = m.curvature * drum_radius;
  return m;
}

}  // namespace grancal::analysis
