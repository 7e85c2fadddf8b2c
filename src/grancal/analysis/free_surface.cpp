#include "grancal/analysis/free_surface.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::analysis {

namespace {

struct AxialRange {
  double from = 0, to = 0;
};

void check_settings(const SurfaceSettings& s) {
  require_positive("surface cell_size_diameters", s.cell_size_diameters);
  require_in_half_open("surface threshold_fraction", s.threshold_fraction, 0.0, 1.0);
  require_non_negative("surface end_wall_exclusion_diameters", s.end_wall_exclusion_diameters);
  require_in_half_open("surface min_bulk_fraction", s.min_bulk_fraction, 0.0, 1.0);
  require_non_negative("surface front_layer_diameters", s.front_layer_diameters);
}

bool inside_radius(const PlanePoint& q, double radius) { return q.u * q.u + q.v * q.v <= radius * radius; }

// End walls: at +-depth/2 when known, else the particles' own axial extent.
AxialRange measurement_range(const io::Snapshot& s, const DrumFrame& frame, double exclusion) {
  AxialRange r{-frame.depth() / 2, frame.depth() / 2};
  if (frame.depth() == 0.0) {
    r = {INFINITY, -INFINITY};
    for (std::size_t i = 0; i < s.size(); ++i) {
      const PlanePoint q = frame.project(s.position[i]);
      if (!inside_radius(q, frame.radius())) continue;
      r.from = std::min(r.from, q.s - s.radius[i]);
      r.to = std::max(r.to, q.s + s.radius[i]);
    }
  }
  r.from += exclusion;
  r.to -= exclusion;
  return r;
}

// The front layer: the `thickness` nearest the front end wall (-axis), as a camera looking
// through the front plate sees it; no exclusion at that wall (its rise is what the camera sees).
AxialRange front_layer_range(const io::Snapshot& s, const DrumFrame& frame, double thickness) {
  AxialRange r = measurement_range(s, frame, 0.0);
  r.to = std::min(r.to, r.from + thickness);
  return r;
}

class FractionGrid {
 public:
  FractionGrid(double radius, double h) : h_(h), origin_(-radius - 2 * h) {
    n_ = static_cast<int>(std::ceil(2 * (radius + 2 * h) / h)) + 1;
    phi_.assign(static_cast<std::size_t>(n_) * static_cast<std::size_t>(n_), 0.0);
  }
  // Cloud-in-cell deposit of `amount` at (u, v).
  void deposit(double u, double v, double amount) {
    const double x = (u - origin_) / h_, y = (v - origin_) / h_;
    const int i = static_cast<int>(std::floor(x)), j = static_cast<int>(std::floor(y));
    if (i < 0 || j < 0 || i + 1 >= n_ || j + 1 >= n_) return;
    const double fx = x - i, fy = y - j;
    at(i, j) += amount * (1 - fx) * (1 - fy);
    at(i + 1, j) += amount * fx * (1 - fy);
    at(i, j + 1) += amount * (1 - fx) * fy;
    at(i + 1, j + 1) += amount * fx * fy;
  }
  double& at(int i, int j) { return phi_[static_cast<std::size_t>(j) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(i)]; }
  double at(int i, int j) const { return phi_[static_cast<std::size_t>(j) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(i)]; }
  double coordinate(int k) const { return origin_ + k * h_; }
  int size() const { return n_; }
  const std::vector<double>& values() const { return phi_; }

 private:
  double h_, origin_;
  int n_;
  std::vector<double> phi_;
};

double median(std::vector<double> values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

// phi_bulk: the median of nodes denser than half of the 90th percentile of occupied nodes.
double bulk_fraction(const std::vector<double>& phi) {
  std::vector<double> occupied;
  for (double p : phi) {
    if (p > 0) occupied.push_back(p);
  }
  if (occupied.empty()) return 0.0;
  std::sort(occupied.begin(), occupied.end());
  const double p90 = occupied[static_cast<std::size_t>(0.9 * static_cast<double>(occupied.size() - 1))];
  std::vector<double> dense;
  for (double p : occupied) {
    if (p >= 0.5 * p90) dense.push_back(p);
  }
  return median(std::move(dense));
}

// Scans column i downwards; returns the interpolated surface height, or NaN when the
// column holds no run of two dense nodes.
double column_surface(const FractionGrid& g, int i, double threshold) {
  for (int j = g.size() - 2; j >= 1; --j) {
    if (g.at(i, j) >= threshold && g.at(i, j - 1) >= threshold) {
      const double above = g.at(i, j + 1);  // < threshold, else the scan would have stopped higher
      const double t = (g.at(i, j) - threshold) / (g.at(i, j) - above);
      return g.coordinate(j) + t * (g.coordinate(j + 1) - g.coordinate(j));
    }
  }
  return NAN;
}

}  // namespace

SurfaceProfile measure_free_surface(const io::Snapshot& s, const DrumFrame& frame, const SurfaceSettings& settings) {
  check_settings(settings);
  if (s.empty()) throw Error("free surface: the snapshot holds no particles");
  const double d_all = 2.0 * io::mean_radius(s);
  const AxialRange range = settings.front_layer_diameters > 0
                               ? front_layer_range(s, frame, settings.front_layer_diameters * d_all)
                               : measurement_range(s, frame, settings.end_wall_exclusion_diameters * d_all);

  SurfaceProfile out;
  double diameter_sum = 0;
  std::vector<std::size_t> used;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const PlanePoint q = frame.project(s.position[i]);
    if (!inside_radius(q, frame.radius()) || q.s < range.from || q.s > range.to) continue;
    used.push_back(i);
    diameter_sum += 2 * s.radius[i];
  }
  if (used.empty() && !(range.to > range.from)) {
    throw Error(fmt::format("free surface: no particle lies inside the drum (radius {} m about its axis); check centre, "
                            "axis and radius",
                            frame.radius()));
  }
  if (used.empty()) {
    throw Error(fmt::format("free surface: no particle lies inside the drum (radius {} m, axial range {} to {} m after "
                            "excluding {} particle diameters at the end walls); check centre, axis, radius and depth",
                            frame.radius(), range.from, range.to, settings.end_wall_exclusion_diameters));
  }
  out.particles_used = used.size();
  out.mean_diameter = diameter_sum / static_cast<double>(used.size());
  out.cell_size = settings.cell_size_diameters * out.mean_diameter;
  out.axial_from = range.from;
  out.axial_to = range.to;

  FractionGrid grid(frame.radius(), out.cell_size);
  const double node_volume = out.cell_size * out.cell_size * (range.to - range.from);
  for (std::size_t i : used) {
    const PlanePoint q = frame.project(s.position[i]);
    grid.deposit(q.u, q.v, 4.0 / 3.0 * pi * std::pow(s.radius[i], 3) / node_volume);
  }
  out.bulk_fraction = bulk_fraction(grid.values());
  if (out.bulk_fraction < settings.min_bulk_fraction) {
    throw Error(fmt::format("free surface: no dense bed among {} particles (bulk solid fraction {:.3g} < {}): are all "
                            "particles airborne?",
                            used.size(), out.bulk_fraction, settings.min_bulk_fraction));
  }
  const double threshold = settings.threshold_fraction * out.bulk_fraction;
  for (int i = 0; i < grid.size(); ++i) {
    const double v = column_surface(grid, i, threshold);
    if (std::isfinite(v)) {
      out.u.push_back(grid.coordinate(i));
      out.v.push_back(v);
    }
  }
  if (out.u.size() < 3) {
    throw Error(fmt::format("free surface: no dense bed found among {} particles (fewer than 3 grid columns hold two "
                            "nodes above {:.3g} solid fraction): are all particles airborne?",
                            used.size(), threshold));
  }
  return out;
}

io::Snapshot front_layer_of(const io::Snapshot& s, const DrumFrame& frame, double diameters) {
  require_positive("front layer diameters", diameters);
  if (s.empty()) return s;
  const AxialRange range = front_layer_range(s, frame, diameters * 2.0 * io::mean_radius(s));
  std::vector<std::uint8_t> keep(s.size(), 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double axial = frame.project(s.position[i]).s;
    keep[i] = axial >= range.from && axial <= range.to;
  }
  return io::subset(s, keep);
}

double surface_height(const SurfaceProfile& p, double u) {
  if (p.u.empty()) return NAN;
  if (u <= p.u.front()) return p.v.front();
  if (u >= p.u.back()) return p.v.back();
  const auto it = std::upper_bound(p.u.begin(), p.u.end(), u);
  const std::size_t k = static_cast<std::size_t>(it - p.u.begin());
  const double t = (u - p.u[k - 1]) / (p.u[k] - p.u[k - 1]);
  return p.v[k - 1] + t * (p.v[k] - p.v[k - 1]);
}

}  // namespace grancal::analysis
