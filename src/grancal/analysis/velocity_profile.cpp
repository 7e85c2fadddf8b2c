#include "grancal/analysis/velocity_profile.hpp"

#include <cmath>

#include "grancal/core/error.hpp"

namespace grancal::analysis {

namespace {

struct LineAxes {
  double tu, tv;  // downhill tangent
  double nu, nv;  // upward normal
  double offset;  // n.p of points on the line
};

LineAxes axes_of(const LineFit& fit) {
  const double len = std::sqrt(1 + fit.slope * fit.slope);
  LineAxes a{};
  a.nu = -fit.slope / len;
  a.nv = 1 / len;
  const double sign = fit.slope >= 0 ? -1.0 : 1.0;  // downhill: towards the low side
  a.tu = sign / len;
  a.tv = sign * fit.slope / len;
  a.offset = fit.intercept / len;  // n.(0, a) = intercept / len
  return a;
}

double zero_crossing(const VelocityProfile& p) {
  bool seen_positive = false;
  for (std::size_t k = 0; k < p.depth.size(); ++k) {
    if (p.depth[k] < 0 && !seen_positive && p.velocity[k] <= 0) continue;  // above the line
    if (p.velocity[k] > 0) {
      seen_positive = true;
      continue;
    }
    if (!seen_positive) return 0.0;  // no downhill flow at the surface
    const double v0 = p.velocity[k - 1], v1 = p.velocity[k];
    return p.depth[k - 1] + (p.depth[k] - p.depth[k - 1]) * v0 / (v0 - v1);
  }
  return NAN;
}

}  // namespace

VelocityProfile measure_velocity_profile(const io::Snapshot& s, const DrumFrame& frame, const AngleMeasurement& angle,
                                         const ProfileSettings& cfg) {
  require_positive("profile bin_width_diameters", cfg.bin_width_diameters);
  require_positive("profile strip_half_width_diameters", cfg.strip_half_width_diameters);
  if (s.empty()) throw Error("velocity profile: the snapshot holds no particles");
  const double d = 2 * io::mean_radius(s), bin = cfg.bin_width_diameters * d;
  const LineAxes ax = axes_of(angle.fit);
  const double half_depth = frame.depth() > 0 ? frame.depth() / 2 - cfg.end_wall_exclusion_diameters * d : INFINITY;
  const double top = -bin;  // the first bin starts one bin above the line
  const auto nbins = static_cast<std::size_t>(std::ceil((2 * frame.radius() + bin) / bin));
  std::vector<double> sum(nbins, 0.0);
  std::vector<std::size_t> count(nbins, 0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const PlanePoint q = frame.project(s.position[i]);
    if (std::abs(q.s) > half_depth || std::hypot(q.u, q.v) > frame.radius()) continue;
    if (std::abs(ax.tu * q.u + ax.tv * q.v) > cfg.strip_half_width_diameters * d) continue;
    const double depth = ax.offset - (ax.nu * q.u + ax.nv * q.v);
    if (depth < top) continue;
    const auto k = static_cast<std::size_t>((depth - top) / bin);
    if (k >= nbins) continue;
    const PlanePoint v = frame.project_direction(s.velocity[i]);
    sum[k] += ax.tu * v.u + ax.tv * v.v;
    ++count[k];
  }
  VelocityProfile p;
  for (std::size_t k = 0; k < nbins; ++k) {
    if (count[k] < cfg.min_bin_count) continue;
    p.depth.push_back(top + (static_cast<double>(k) + 0.5) * bin);
    p.velocity.push_back(sum[k] / static_cast<double>(count[k]));
    p.count.push_back(count[k]);
  }
  if (p.depth.empty()) throw Error("velocity profile: no particle lies near the normal through the drum centre");
  p.active_layer_thickness = zero_crossing(p);
  p.surface_speed = p.velocity.front();
  for (std::size_t k = 0; k < p.depth.size(); ++k) {
    if (p.depth[k] >= 0) {
      p.surface_speed = p.velocity[k];
      break;
    }
  }
  return p;
}

}  // namespace grancal::analysis
