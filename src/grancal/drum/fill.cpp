#include "grancal/drum/fill.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/random.hpp"

namespace grancal::drum {
namespace {

// Unit vectors of the cross-section: up (against gravity, across the axis) and u (horizontal).
void cross_section_frame(const DrumSetup& s, Vec3& up, Vec3& u) {
  const Vec3 g_across = s.gravity - s.axis * dot(s.gravity, s.axis);
  up = normalized(-g_across);
  u = cross(up, s.axis);
}

struct Site { double height, across; Vec3 p; };

// The sites of the loose placement lattice inside the drum (spacing 2.1 r_max), lowest
// layer first. Enumeration stops after the layer that brings the count to `enough`: a
// large drum with small particles never enumerates sites it will not use.
std::vector<Site> lattice_sites(const DrumSetup& s, std::size_t enough) {
  double r_max = 0.0;
  for (const ParticleClass& pc : s.classes) r_max = std::max(r_max, pc.radius);
  Vec3 up, u;
  cross_section_frame(s, up, u);
  const double a = 2.1 * r_max;  // lattice spacing; jitter below keeps gaps >= 0.027 r_max
  const double reach_r = s.drum_radius - 1.05 * r_max, reach_l = 0.5 * s.drum_depth - 1.05 * r_max;
  std::vector<Site> sites;
  const int nr = static_cast<int>(s.drum_radius / a) + 1, nl = static_cast<int>(0.5 * s.drum_depth / a) + 1;
  for (int iv = -nr; iv <= nr && sites.size() < enough; ++iv)
    for (int iu = -nr; iu <= nr; ++iu)
      for (int il = -nl; il <= nl; ++il) {
        const double hv = iv * a, hu = iu * a, hl = il * a;
        if (std::hypot(hu, hv) > reach_r || std::abs(hl) > reach_l) continue;
        sites.push_back({hv, hu, s.center + up * hv + u * hu + s.axis * hl});
      }
  return sites;
}

void require_fit(const DrumSetup& s, std::size_t capacity) {
  const auto n = static_cast<std::size_t>(s.particle_count);
  if (capacity < n)
    throw InputError(s.spec.fill.where_target,
                     fmt::format("the fill of {} particles does not fit the drum: it holds {} in a loose lattice "
                                 "(reduce the fill or enlarge the drum)", n, capacity));
}

}  // namespace

void check_fill_fits(const DrumSetup& s) { require_fit(s, lattice_sites(s, static_cast<std::size_t>(s.particle_count)).size()); }

void place_particles(const DrumSetup& s, State& state) {
  double r_max = 0.0;
  for (const ParticleClass& pc : s.classes) r_max = std::max(r_max, pc.radius);
  const double a = 2.1 * r_max;
  std::vector<Site> sites = lattice_sites(s, static_cast<std::size_t>(s.particle_count));
  require_fit(s, sites.size());
  const auto n = static_cast<std::size_t>(s.particle_count);
  std::stable_sort(sites.begin(), sites.end(), [](const Site& x, const Site& y) { return x.height < y.height; });
  sites.resize(n);

  // exact class counts by number fraction (largest remainder), in a seeded random order
  std::vector<int> cls;
  cls.reserve(n);
  double carried = 0.0;
  for (std::size_t k = 0; k < s.classes.size(); ++k) {
    carried += s.classes[k].number_fraction * static_cast<double>(n);
    const auto upto = k + 1 == s.classes.size() ? n : static_cast<std::size_t>(std::llround(carried));
    while (cls.size() < upto) cls.push_back(static_cast<int>(k));
  }
  Random rng(s.spec.info.seed);
  if (s.spec.fill.arrangement == spec::Arrangement::segregated_halves) {
    // classes in type order along u: first type on the -u side
    std::stable_sort(cls.begin(), cls.end(), [&](int x, int y) { return s.classes[x].type < s.classes[y].type; });
    std::stable_sort(sites.begin(), sites.end(), [](const Site& x, const Site& y) { return x.across < y.across; });
  } else {
    std::shuffle(cls.begin(), cls.end(), rng.engine());
  }
  state.particles.reserve(state.particles.size() + static_cast<int>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const ParticleClass& pc = s.classes[static_cast<std::size_t>(cls[k])];
    const Vec3 jitter{rng.uniform(-0.01, 0.01) * a, rng.uniform(-0.01, 0.01) * a, rng.uniform(-0.01, 0.01) * a};
    state.particles.add(pc.type, pc.radius, pc.density, sites[k].p + jitter);
  }
  state.particles_changed();
}

double settled_fill_fraction(const DrumSetup& s, const ParticleStore& p) {
  if (p.empty()) return 0.0;
  Vec3 up, u;
  cross_section_frame(s, up, u);
  std::vector<double> top(static_cast<std::size_t>(p.size()));
  for (int i = 0; i < p.size(); ++i) top[i] = dot(p.x[i] - s.center, up) + p.radius[i];
  const std::size_t k = top.size() - std::max<std::size_t>(1, top.size() / 50);
  std::nth_element(top.begin(), top.begin() + static_cast<std::ptrdiff_t>(k), top.end());
  std::vector<double> upper(top.begin() + static_cast<std::ptrdiff_t>(k), top.end());
  std::nth_element(upper.begin(), upper.begin() + static_cast<std::ptrdiff_t>(upper.size() / 2), upper.end());
  const double R = s.drum_radius;
  const double z = std::clamp(upper[upper.size() / 2], -R, R);
  // area below the chord at height z: R^2 acos(-z/R) + z sqrt(R^2 - z^2)
  const double area = R * R * std::acos(-z / R) + z * std::sqrt(std::max(0.0, (R - z) * (R + z)));
  return area / (pi * R * R);
}

double level_for_fill(double drum_radius, double f) {
  const double R = drum_radius;
  auto area = [&](double z) { return R * R * std::acos(-z / R) + z * std::sqrt(std::max(0.0, (R - z) * (R + z))); };
  double lo = -R, hi = R;
  for (int k = 0; k < 100; ++k) {  // area(z) increases with z: bisection
    const double mid = 0.5 * (lo + hi);
    (area(mid) < f * pi * R * R ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<std::uint8_t> particles_above(const DrumSetup& s, const ParticleStore& p, double level) {
  Vec3 up, u;
  cross_section_frame(s, up, u);
  std::vector<std::uint8_t> flag(static_cast<std::size_t>(p.size()), 0);
  for (int i = 0; i < p.size(); ++i) flag[i] = dot(p.x[i] - s.center, up) + p.radius[i] > level ? 1 : 0;
  return flag;
}

}  // namespace grancal::drum
