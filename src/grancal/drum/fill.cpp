#include "grancal/drum/fill.hpp"

#include <algorithm>
#include <array>
#include <optional>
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

double largest_radius(const DrumSetup& s) {
  double r_max = 0.0;
  for (const ParticleClass& pc : s.classes) r_max = std::max(r_max, pc.radius);
  return r_max;
}

// Area of a disc of radius R below the chord at height z: R^2 acos(-z/R) + z sqrt(R^2 - z^2).
double segment_area(double R, double z) {
  z = std::clamp(z, -R, R);
  return R * R * std::acos(-z / R) + z * std::sqrt(std::max(0.0, (R - z) * (R + z)));
}

// The particle classes of the fill, one entry per particle: exact counts by number fraction
// (largest remainder), in a seeded random order.
std::vector<int> class_sequence(const DrumSetup& s, Random& rng) {
  const auto n = static_cast<std::size_t>(s.particle_count);
  std::vector<int> cls;
  cls.reserve(n);
  double carried = 0.0;
  for (std::size_t k = 0; k < s.classes.size(); ++k) {
    carried += s.classes[k].number_fraction * static_cast<double>(n);
    const auto upto = k + 1 == s.classes.size() ? n : static_cast<std::size_t>(std::llround(carried));
    while (cls.size() < upto) cls.push_back(static_cast<int>(k));
  }
  std::shuffle(cls.begin(), cls.end(), rng.engine());
  return cls;
}

double solid_volume(const DrumSetup& s) {
  double v = 0.0;
  for (const ParticleClass& pc : s.classes)
    v += pc.number_fraction * static_cast<double>(s.particle_count) * 4.0 / 3.0 * pi * pc.radius * pc.radius * pc.radius;
  return v;
}

// ---- the loose random placement --------------------------------------------------------

// The region the loose placement fills: the drum's cross-section, shrunk by the largest
// radius (and a small gap), below the height `top`, over the drum's depth less a radius at
// each end.
struct LooseRegion {
  double radius = 0.0;      // R - 1.02 r_max
  double half_depth = 0.0;  // L/2 - 1.02 r_max
  double top = 0.0;         // height of its flat top above the drum centre
  double solid_fraction = 0.0;
};

// Sizes the region so that the fill occupies loose_solid_fraction of it; a fill that needs
// the whole drum at that fraction is packed closer, up to max_loose_solid_fraction. Returns
// nothing when even that does not hold it.
std::optional<LooseRegion> loose_region(const DrumSetup& s) {
  const double r_max = largest_radius(s);
  LooseRegion g;
  g.radius = s.drum_radius - 1.02 * r_max;
  g.half_depth = 0.5 * s.drum_depth - 1.02 * r_max;
  if (g.radius <= 0.0 || g.half_depth <= 0.0) return std::nullopt;
  const double solid = solid_volume(s), depth = 2.0 * g.half_depth;
  const double whole = pi * g.radius * g.radius * depth;
  if (solid > max_loose_solid_fraction * whole) return std::nullopt;
  if (solid >= loose_solid_fraction * whole) {
    g.top = g.radius;
    g.solid_fraction = solid / whole;
    return g;
  }
  // the height whose segment of the region's circle holds that area
  g.top = level_for_fill(g.radius, solid / (loose_solid_fraction * depth) / (pi * g.radius * g.radius));
  g.solid_fraction = loose_solid_fraction;
  return g;
}

// Uniform cells of side >= 2 r_max over the region's bounding box: each holds the indices of
// the particles whose centre lies in it, so an overlap test reads 27 cells.
class PlacementGrid {
 public:
  PlacementGrid(const LooseRegion& g, double r_max) : cell_(2.0 * r_max) {
    lo_ = {-g.radius, -g.radius, -g.half_depth};
    n_[0] = std::max(1, static_cast<int>(2.0 * g.radius / cell_));
    n_[1] = std::max(1, static_cast<int>((g.top + g.radius) / cell_));
    n_[2] = std::max(1, static_cast<int>(2.0 * g.half_depth / cell_));
    heads_.assign(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2], -1);
  }
  // Local coordinates: (u, height, axial).
  bool overlaps(const Vec3& c, double r, const std::vector<Vec3>& at, const std::vector<double>& radius) const {
    const auto k = cell_of(c);
    for (int a = std::max(0, k[0] - 1); a <= std::min(n_[0] - 1, k[0] + 1); ++a)
      for (int b = std::max(0, k[1] - 1); b <= std::min(n_[1] - 1, k[1] + 1); ++b)
        for (int d = std::max(0, k[2] - 1); d <= std::min(n_[2] - 1, k[2] + 1); ++d)
          for (int j = heads_[index(a, b, d)]; j >= 0; j = next_[static_cast<std::size_t>(j)]) {
            const double reach = r + radius[static_cast<std::size_t>(j)];
            if (norm2(at[static_cast<std::size_t>(j)] - c) < reach * reach) return true;
          }
    return false;
  }
  void insert(const Vec3& c, int j) {
    const auto k = cell_of(c);
    const std::size_t cell = index(k[0], k[1], k[2]);
    next_.push_back(heads_[cell]);
    heads_[cell] = j;
  }

 private:
  std::array<int, 3> cell_of(const Vec3& c) const {
    const Vec3 rel = c - lo_;
    return {std::clamp(static_cast<int>(rel.x / cell_), 0, n_[0] - 1), std::clamp(static_cast<int>(rel.y / cell_), 0, n_[1] - 1),
            std::clamp(static_cast<int>(rel.z / cell_), 0, n_[2] - 1)};
  }
  std::size_t index(int a, int b, int d) const {
    return (static_cast<std::size_t>(a) * static_cast<std::size_t>(n_[1]) + static_cast<std::size_t>(b)) * static_cast<std::size_t>(n_[2]) +
           static_cast<std::size_t>(d);
  }
  double cell_;
  Vec3 lo_;
  std::array<int, 3> n_{};
  std::vector<int> heads_, next_;
};

// The horizontal coordinate u that splits the region's cross-section so that the part at
// u < split holds `share` of its area (columns integrated numerically).
double split_for_share(const LooseRegion& g, double share) {
  constexpr int columns = 4000;
  std::vector<double> cumulative(columns + 1, 0.0);
  const double du = 2.0 * g.radius / columns;
  for (int k = 0; k < columns; ++k) {
    const double u = -g.radius + (k + 0.5) * du;
    const double half = std::sqrt(std::max(0.0, g.radius * g.radius - u * u));
    cumulative[static_cast<std::size_t>(k) + 1] = cumulative[static_cast<std::size_t>(k)] + std::max(0.0, std::min(g.top, half) + half) * du;
  }
  const double want = share * cumulative.back();
  const auto at = std::lower_bound(cumulative.begin(), cumulative.end(), want);
  return -g.radius + static_cast<double>(at - cumulative.begin()) * du;
}

// Random sequential addition: each particle at a uniformly random spot of its part of the
// region where it overlaps none placed before, largest first. Returns false if a particle
// finds no spot in max_tries (the region is too full for this method).
bool place_loose(const DrumSetup& s, const LooseRegion& g, Random& rng, std::vector<int> cls, State& state) {
  Vec3 up, u;
  cross_section_frame(s, up, u);
  const double r_max = largest_radius(s);
  // the u range of each particle: the whole region, or (segregated halves) its type's part,
  // sized by that type's share of the solid volume
  double split = 0.0;
  int first_type = 0;
  const bool segregated = s.spec.fill.arrangement == spec::Arrangement::segregated_halves;
  if (segregated) {
    first_type = s.classes.front().type;
    for (const ParticleClass& pc : s.classes) first_type = std::min(first_type, pc.type);
    double first = 0.0;
    for (const ParticleClass& pc : s.classes)
      if (pc.type == first_type) first += pc.number_fraction * pc.radius * pc.radius * pc.radius;
    double all = 0.0;
    for (const ParticleClass& pc : s.classes) all += pc.number_fraction * pc.radius * pc.radius * pc.radius;
    split = split_for_share(g, first / all);
  }
  std::stable_sort(cls.begin(), cls.end(), [&](int a, int b) { return s.classes[a].radius > s.classes[b].radius; });
  PlacementGrid grid(g, r_max);
  std::vector<Vec3> at;  // local (u, height, axial)
  std::vector<double> radius;
  at.reserve(cls.size());
  radius.reserve(cls.size());
  constexpr int max_tries = 20000;
  for (int c : cls) {
    const ParticleClass& pc = s.classes[static_cast<std::size_t>(c)];
    const double reach = s.drum_radius - 1.02 * pc.radius;  // its centre's distance from the axis
    double u_lo = -reach, u_hi = reach;
    if (segregated) (pc.type == first_type ? u_hi : u_lo) = split;
    bool placed = false;
    for (int t = 0; t < max_tries && !placed; ++t) {
      const Vec3 p{rng.uniform(u_lo, u_hi), rng.uniform(-reach, g.top), rng.uniform(-g.half_depth, g.half_depth)};
      if (p.x * p.x + p.y * p.y > reach * reach || grid.overlaps(p, pc.radius, at, radius)) continue;
      grid.insert(p, static_cast<int>(at.size()));
      at.push_back(p);
      radius.push_back(pc.radius);
      placed = true;
    }
    if (!placed) return false;
  }
  state.particles.reserve(state.particles.size() + static_cast<int>(cls.size()));
  for (std::size_t k = 0; k < cls.size(); ++k) {
    const ParticleClass& pc = s.classes[static_cast<std::size_t>(cls[k])];
    state.particles.add(pc.type, pc.radius, pc.density, s.center + u * at[k].x + up * at[k].y + s.axis * at[k].z);
  }
  return true;
}

// ---- the lattice placement (for fills too dense for the loose one) ---------------------

struct Site { double height, across; Vec3 p; };

// The sites of the loose placement lattice inside the drum (spacing 2.1 r_max), lowest
// layer first. Enumeration stops after the layer that brings the count to `enough`: a
// large drum with small particles never enumerates sites it will not use.
std::vector<Site> lattice_sites(const DrumSetup& s, std::size_t enough) {
  const double r_max = largest_radius(s);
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

void place_lattice(const DrumSetup& s, Random& rng, std::vector<int> cls, State& state) {
  const double a = 2.1 * largest_radius(s);
  std::vector<Site> sites = lattice_sites(s, static_cast<std::size_t>(s.particle_count));
  require_fit(s, sites.size());
  const auto n = static_cast<std::size_t>(s.particle_count);
  std::stable_sort(sites.begin(), sites.end(), [](const Site& x, const Site& y) { return x.height < y.height; });
  sites.resize(n);
  if (s.spec.fill.arrangement == spec::Arrangement::segregated_halves) {
    // classes in type order along u: first type on the -u side
    std::stable_sort(cls.begin(), cls.end(), [&](int x, int y) { return s.classes[x].type < s.classes[y].type; });
    std::stable_sort(sites.begin(), sites.end(), [](const Site& x, const Site& y) { return x.across < y.across; });
  }
  state.particles.reserve(state.particles.size() + static_cast<int>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const ParticleClass& pc = s.classes[static_cast<std::size_t>(cls[k])];
    const Vec3 jitter{rng.uniform(-0.01, 0.01) * a, rng.uniform(-0.01, 0.01) * a, rng.uniform(-0.01, 0.01) * a};
    state.particles.add(pc.type, pc.radius, pc.density, sites[k].p + jitter);
  }
}

}  // namespace

void check_fill_fits(const DrumSetup& s) {
  if (loose_region(s)) return;
  require_fit(s, lattice_sites(s, static_cast<std::size_t>(s.particle_count)).size());
}

Placement place_particles(const DrumSetup& s, State& state) {
  Random rng(s.spec.info.seed);
  const std::vector<int> cls = class_sequence(s, rng);
  Placement result;
  if (const auto region = loose_region(s)) {
    if (place_loose(s, *region, rng, cls, state)) {
      state.particles_changed();
      result.method = Placement::Method::loose_random;
      result.solid_fraction = region->solid_fraction;
      result.top_height = region->top;
      return result;
    }
    // a particle found no room: the fill is too dense for this method; the lattice takes it
  }
  place_lattice(s, rng, cls, state);
  state.particles_changed();
  result.method = Placement::Method::lattice;
  result.solid_fraction = solid_volume(s) / (pi * s.drum_radius * s.drum_radius * s.drum_depth);
  result.top_height = NAN;
  return result;
}

namespace {

// Volume of a sphere (centre height c, radius r) between the heights lo and hi.
double sphere_volume_between(double c, double r, double lo, double hi) {
  // volume below height h of the sphere: pi t^2 (3r - t) / 3 with t = h - (c - r) in [0, 2r]
  const auto below = [&](double h) {
    const double t = std::clamp(h - (c - r), 0.0, 2.0 * r);
    return pi * t * t * (3.0 * r - t) / 3.0;
  };
  return below(hi) - below(lo);
}

// The old surface estimate: median height (along up) of the top 2 % of particles plus their radius.
double top_two_percent_height(const DrumSetup& s, const ParticleStore& p, const Vec3& up) {
  std::vector<double> top(static_cast<std::size_t>(p.size()));
  for (int i = 0; i < p.size(); ++i) top[static_cast<std::size_t>(i)] = dot(p.x[i] - s.center, up) + p.radius[i];
  const std::size_t k = top.size() - std::max<std::size_t>(1, top.size() / 50);
  std::nth_element(top.begin(), top.begin() + static_cast<std::ptrdiff_t>(k), top.end());
  std::vector<double> upper(top.begin() + static_cast<std::ptrdiff_t>(k), top.end());
  std::nth_element(upper.begin(), upper.begin() + static_cast<std::ptrdiff_t>(upper.size() / 2), upper.end());
  return upper[upper.size() / 2];
}

}  // namespace

double settled_surface_height(const DrumSetup& s, const ParticleStore& p) {
  if (p.empty()) return -s.drum_radius;
  Vec3 up, u;
  cross_section_frame(s, up, u);
  const double R = s.drum_radius;
  double d = 0.0;
  for (double r : p.radius) d = std::max(d, 2.0 * r);
  // the central column: |u| < R/3, away from the end walls
  const double half_u = R / 3.0, half_l = std::max(0.5 * s.drum_depth - 2.0 * d, 0.25 * s.drum_depth);
  const double z_lo = -std::sqrt(R * R - half_u * half_u), slab = 0.25 * d;
  std::vector<double> height, radius;
  for (int i = 0; i < p.size(); ++i) {
    const Vec3 rel = p.x[i] - s.center;
    if (std::abs(dot(rel, u)) < half_u && std::abs(dot(rel, s.axis)) < half_l) {
      height.push_back(dot(rel, up));
      radius.push_back(p.radius[i]);
    }
  }
  if (height.size() < 50) return top_two_percent_height(s, p, up);  // too few to profile
  const double column_area = 2.0 * half_u * 2.0 * half_l;
  // solid fraction profile in slabs of d/4
  const int slabs = static_cast<int>(std::ceil((R - z_lo) / slab));
  std::vector<double> solid(static_cast<std::size_t>(slabs), 0.0);
  for (std::size_t i = 0; i < height.size(); ++i) {
    const double c = height[i], r = radius[i];
    const int first = std::max(0, static_cast<int>(std::floor((c - r - z_lo) / slab)));
    const int last = std::min(slabs - 1, static_cast<int>(std::floor((c + r - z_lo) / slab)));
    for (int k = first; k <= last; ++k)
      solid[static_cast<std::size_t>(k)] += sphere_volume_between(c, r, z_lo + k * slab, z_lo + (k + 1) * slab);
  }
  std::vector<double> fraction(solid.size());
  for (std::size_t k = 0; k < solid.size(); ++k) fraction[k] = solid[k] / (column_area * slab);
  std::vector<double> filled;
  for (double f : fraction)
    if (f > 0.0) filled.push_back(f);
  std::sort(filled.begin(), filled.end());
  const double plateau = filled[static_cast<std::size_t>(0.9 * static_cast<double>(filled.size() - 1))];
  // the highest slab still at half the plateau: the surface lies there, within a few d
  int top = slabs - 1;
  while (top > 0 && fraction[static_cast<std::size_t>(top)] < 0.5 * plateau) --top;
  const int ref = top - static_cast<int>(std::lround(3.0 * d / slab));  // 3 d below it: inside the bed
  const int base = static_cast<int>(std::lround(d / slab));              // d above the column's bottom
  if (ref - base < static_cast<int>(std::lround(2.0 * d / slab))) return top_two_percent_height(s, p, up);  // too shallow
  // the bed's own solid fraction below ref, and the material above it spread at that fraction
  double inside = 0.0, above = 0.0;
  for (int k = base; k < ref; ++k) inside += solid[static_cast<std::size_t>(k)];
  for (int k = ref; k < slabs; ++k) above += solid[static_cast<std::size_t>(k)];
  const double phi = inside / (column_area * slab * (ref - base));
  return z_lo + ref * slab + above / (phi * column_area);
}

double settled_fill_fraction(const DrumSetup& s, const ParticleStore& p) {
  if (p.empty()) return 0.0;
  const double R = s.drum_radius;
  return segment_area(R, settled_surface_height(s, p)) / (pi * R * R);
}

double bed_solid_fraction(const DrumSetup& s, const ParticleStore& p) {
  const double fill = settled_fill_fraction(s, p);
  if (fill <= 0.0) return 0.0;
  double solid = 0.0;
  for (int i = 0; i < p.size(); ++i) solid += 4.0 / 3.0 * pi * p.radius[i] * p.radius[i] * p.radius[i];
  return solid / (fill * pi * s.drum_radius * s.drum_radius * s.drum_depth);
}

double level_for_fill(double drum_radius, double f) {
  const double R = drum_radius;
  double lo = -R, hi = R;
  for (int k = 0; k < 100; ++k) {  // the segment area increases with z: bisection
    const double mid = 0.5 * (lo + hi);
    (segment_area(R, mid) < f * pi * R * R ? lo : hi) = mid;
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
