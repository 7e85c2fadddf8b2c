#include "grancal/analysis/regime.hpp"

#include <algorithm>
#include <cmath>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::analysis {

std::string_view to_string(Regime r) {
  switch (r) {
    case Regime::slipping: return "slipping";
    case Regime::slumping: return "slumping";
    case Regime::rolling: return "rolling";
    case Regime::cascading: return "cascading";
    case Regime::cataracting: return "cataracting";
    case Regime::centrifuging: return "centrifuging";
    case Regime::insufficient_data: return "insufficient data";
  }
  return "unknown";
}

double froude_number(double rpm, double drum_radius, double g) {
  require_positive("gravity (m/s^2)", g);
  const double w = 2 * pi * rpm / 60;  // rad/s
  return w * w * drum_radius / g;
}

namespace {

bool known(double rpm) { return std::isfinite(rpm) && rpm > 0; }

// Height above the fitted line, measured along the line's normal.
double height_above_surface(const AngleMeasurement& a, const PlanePoint& q) {
  return (q.v - a.fit.intercept - a.fit.slope * q.u) / std::sqrt(1 + a.fit.slope * a.fit.slope);
}

// Signed rotation sense of the near-wall bed, <v_t / r> about the axis.
struct WallMotion {
  double mean_ratio = 0;  // <v_t / r> (rad/s)
  std::size_t count = 0;
};

}  // namespace

SnapshotFeatures measure_snapshot_features(const io::Snapshot& s, const DrumFrame& frame, const AngleMeasurement& a,
                                           double rpm, const FeatureSettings& cfg) {
  if (s.empty()) throw Error("regime features: the snapshot holds no particles");
  const double d = 2 * io::mean_radius(s), R = frame.radius();
  const double w = known(rpm) ? 2 * pi * rpm / 60 : NAN;
  std::size_t airborne = 0, carried = 0, inside = 0;
  double speed_sum = 0;
  WallMotion wall;
  std::vector<std::size_t> bed;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const PlanePoint q = frame.project(s.position[i]);
    const double r = std::hypot(q.u, q.v);
    if (r > R) continue;
    ++inside;
    speed_sum += norm(s.velocity[i]);
    const bool near_wall = r >= R - cfg.wall_band_diameters * d;
    const double h = height_above_surface(a, q);
    if (h > cfg.gap_diameters * d) {
      if (!near_wall) ++airborne;
      else if (q.v > 0) ++carried;
      continue;
    }
    bed.push_back(i);
    if (near_wall && h < -d && r > 0) {
      const PlanePoint vel = frame.project_direction(s.velocity[i]);
      // axis x (u h + v up) = v h - u up, so the speed along positive rotation about the
      // axis is (v v_u - u v_v) / r and the angular rate (v v_u - u v_v) / r^2.
      wall.mean_ratio += (q.v * vel.u - q.u * vel.v) / (r * r);
      ++wall.count;
    }
  }
  SnapshotFeatures f;
  if (inside == 0) throw Error("regime features: no particle lies inside the drum");
  f.airborne_share = static_cast<double>(airborne) / static_cast<double>(inside);
  f.carried_over_top_share = static_cast<double>(carried) / static_cast<double>(inside);
  f.mean_speed = speed_sum / static_cast<double>(inside);
  if (wall.count > 0) wall.mean_ratio /= static_cast<double>(wall.count);
  f.rotation_sense = wall.mean_ratio > 0 ? 1 : (wall.mean_ratio < 0 ? -1 : 0);
  if (!known(rpm)) {
    f.wall_slip = f.flowing_share = NAN;
    return f;
  }
  f.wall_slip = wall.count > 0 ? std::clamp(1 - std::abs(wall.mean_ratio) / w, 0.0, 1.0) : NAN;
  const Vec3 omega = frame.axis() * (w * (f.rotation_sense != 0 ? f.rotation_sense : 1));
  std::size_t flowing = 0;
  for (std::size_t i : bed) {
    const Vec3 rigid = cross(omega, s.position[i] - frame.center());
    const PlanePoint dv = frame.project_direction(s.velocity[i] - rigid);
    if (std::hypot(dv.u, dv.v) > cfg.flowing_speed_fraction * w * R) ++flowing;
  }
  f.flowing_share = bed.empty() ? NAN : static_cast<double>(flowing) / static_cast<double>(bed.size());
  return f;
}

std::vector<Avalanche> find_avalanches(std::span<const double> x, double drop_deg) {
  std::vector<Avalanche> out;
  std::size_t k = 0;
  while (k + 1 < x.size()) {
    if (x[k + 1] >= x[k]) {
      ++k;
      continue;
    }
    const std::size_t start = k;
    while (k + 1 < x.size() && x[k + 1] < x[k]) ++k;  // a run of falling samples
    if (x[start] - x[k] >= drop_deg) out.push_back({start, k});
  }
  return out;
}

SeriesFeatures measure_series_features(std::span<const double> t, std::span<const double> x, const FeatureSettings& cfg) {
  if (t.size() != x.size()) throw Error("series features: times and angles differ in length");
  SeriesFeatures f;
  if (x.empty()) return f;
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  f.angle_range_deg = *hi - *lo;
  const std::vector<Avalanche> avalanches = find_avalanches(x, cfg.avalanche_drop_deg);
  f.avalanches = avalanches.size();
  if (avalanches.empty()) return f;
  double total_drop = 0;
  for (const Avalanche& a : avalanches) total_drop += x[a.start] - x[a.end];
  f.first_avalanche_s = t[avalanches.front().start];
  f.avalanche_mean_drop_deg = total_drop / static_cast<double>(f.avalanches);
  if (f.avalanches > 1)
    f.avalanche_period_s = (t[avalanches.back().start] - t[avalanches.front().start]) / static_cast<double>(f.avalanches - 1);
  return f;
}

Regime classify_regime(const RegimeFeatures& f, const RegimeThresholds& th) {
  const SnapshotFeatures& s = f.snapshot;
  auto at_least = [](double value, double threshold) { return std::isfinite(value) && value >= threshold; };
  if (at_least(f.froude, th.centrifuging_froude) || s.carried_over_top_share >= th.centrifuging_carried_share) {
    return Regime::centrifuging;
  }
  if (s.airborne_share >= th.cataracting_airborne_share || s.carried_over_top_share >= th.cataracting_carried_share) {
    return Regime::cataracting;
  }
  if (at_least(s.wall_slip, th.slipping_wall_slip)) return Regime::slipping;
  const bool rests = !std::isfinite(f.resting_share) || f.resting_share >= th.slumping_resting_share;
  if (f.series.avalanches >= th.slumping_avalanches && rests) return Regime::slumping;
  if (std::isfinite(s.flowing_share) && s.flowing_share < th.resting_flowing_share) return Regime::slumping;
  if (f.s_shape_deg >= th.cascading_s_shape_deg || std::abs(f.curvature_normalized) >= th.cascading_curvature) {
    return Regime::cascading;
  }
  return Regime::rolling;
}

}  // namespace grancal::analysis
