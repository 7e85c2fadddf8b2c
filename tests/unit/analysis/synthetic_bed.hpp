#pragma once
// Synthetic drum beds for the analysis tests: spheres on a jittered simple-cubic lattice
// filling the part of the drum below a prescribed surface v = f(u), with a ragged top
// layer, optional airborne particles and optional raised layers at the end walls.
// Frame: axis y through the origin, gravity -z, so u = x and v = z (drum_frame.hpp).
#include <cmath>
#include <functional>

#include "grancal/analysis/drum_frame.hpp"
#include "grancal/core/constants.hpp"
#include "grancal/core/random.hpp"
#include "grancal/io/snapshot.hpp"

namespace grancal::testing {

struct BedSpec {
  double drum_radius = 0.024, depth = 0.025, particle_radius = 0.00053;  // thesis sugar drum
  std::function<double(double)> surface;  // v = f(u), m
  double ragged = 1.0;                    // each particle's cut height jitters by +-ragged * d
  int airborne = 0;                       // particles scattered at least 3 d above the surface
  double end_wall_layer_rise = 0.0;       // m: particles within 1 d of an end wall reach this much higher
  std::uint64_t seed = 1;
};

inline analysis::DrumGeometry geometry_of(const BedSpec& b) {
  analysis::DrumGeometry g;
  g.axis = {0, 1, 0};
  g.radius = b.drum_radius;
  g.depth = b.depth;
  return g;
}

inline void add_particle(io::Snapshot& s, const Vec3& p, const Vec3& v, double r, int type = 1) {
  s.id.push_back(static_cast<std::int64_t>(s.size()) + 1);
  s.type.push_back(type);
  s.position.push_back(p);
  s.velocity.push_back(v);
  s.radius.push_back(r);
}

inline io::Snapshot make_bed(const BedSpec& b) {
  Random rng(b.seed);
  io::Snapshot s;
  const double d = 2 * b.particle_radius, a = 1.02 * d, R = b.drum_radius - b.particle_radius;
  const int nu = static_cast<int>(R / a), ns = static_cast<int>((b.depth / 2 - b.particle_radius) / a);
  for (int k = -ns; k <= ns; ++k) {
    for (int i = -nu; i <= nu; ++i) {
      for (int j = -nu; j <= nu; ++j) {
        const Vec3 p{i * a + rng.uniform(-0.05, 0.05) * a, k * a, j * a + rng.uniform(-0.05, 0.05) * a};
        if (p.x * p.x + p.z * p.z > R * R) continue;
        const bool at_end_wall = std::abs(p.y) > b.depth / 2 - d - b.particle_radius;
        const double top = b.surface(p.x) + rng.uniform(-b.ragged, b.ragged) * d + (at_end_wall ? b.end_wall_layer_rise : 0.0);
        if (p.z <= top) add_particle(s, p, {}, b.particle_radius);
      }
    }
  }
  for (int n = 0; n < b.airborne;) {
    const Vec3 p{rng.uniform(-R, R), rng.uniform(-b.depth / 2 + d, b.depth / 2 - d), rng.uniform(-R, R)};
    if (p.x * p.x + p.z * p.z > R * R || p.z < b.surface(p.x) + 3 * d) continue;
    add_particle(s, p, {0, 0, -0.1}, b.particle_radius);
    ++n;
  }
  return s;
}

// A plane surface inclined at angle_deg (high at +u when high_at_plus) whose distance
// below the drum centre is 0.32 R: a fill of about 30 % of the cross-section.
inline std::function<double(double)> inclined_surface(double angle_deg, double radius, bool high_at_plus = true) {
  const double t = std::tan(angle_deg * pi / 180) * (high_at_plus ? 1 : -1);
  const double offset = 0.32 * radius / std::cos(angle_deg * pi / 180);
  return [t, offset](double u) { return t * u - offset; };
}

}  // namespace grancal::testing
