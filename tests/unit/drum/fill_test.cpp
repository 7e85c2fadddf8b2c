// Filling: the loose random placement and the lattice fallback (count, no overlap, inside the
// drum, class counts, seeded, segregated halves) and the settled bed's surface, fill and
// solid fraction estimators.
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <string>

#include "drum_test_util.hpp"
#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/random.hpp"
#include "grancal/drum/fill.hpp"
#include "grancal/drum/run.hpp"

namespace grancal::drum {
namespace {

using testing::small_case;
using testing::small_setup;

std::string with_line(int line, const std::string& text) {
  std::string out;
  int n = 0;
  std::size_t start = 0;
  while (start < small_case.size()) {
    const std::size_t end = small_case.find('\n', start);
    ++n;
    out += (n == line ? text : small_case.substr(start, end - start)) + "\n";
    start = end + 1;
  }
  return out;
}

TEST(DrumFill, PlacesEveryParticleInsideWithoutOverlap) {
  const DrumSetup s = small_setup();
  State state;
  place_particles(s, state);
  const ParticleStore& p = state.particles;
  ASSERT_EQ(p.size(), s.particle_count);
  for (int i = 0; i < p.size(); ++i) {
    const Vec3 rel = p.x[i] - s.center;
    const double axial = dot(rel, s.axis);
    const double radial = norm(rel - s.axis * axial);
    EXPECT_LE(radial + p.radius[i], s.drum_radius) << "particle " << i;
    EXPECT_LE(std::abs(axial) + p.radius[i], 0.5 * s.drum_depth) << "particle " << i;
    for (int j = i + 1; j < p.size(); ++j)
      ASSERT_GE(norm(p.x[i] - p.x[j]), p.radius[i] + p.radius[j]) << "particles " << i << " and " << j << " overlap";
  }
}

// Loose random placement: at the stated solid fraction below a flat top, random (no two
// particles at a lattice spacing), inside the drum without overlap.
TEST(DrumFill, LooseFillIsRandomBelowAFlatTop) {
  // 48 mm x 25 mm drum, 0.53 mm spheres (the sugar drum's geometry), 3000 of them: a
  // quarter of the thesis's fill, well inside the loose placement's range
  const DrumSetup s = small_setup({"drum.inner_diameter_m=0.048", "drum.depth_m=0.025", "particles.radius_m=0.00053",
                                   "timestep.rayleigh_fraction=0.05"},
                                  with_line(27, "particle_count = 3000"));
  State state;
  const Placement placed = place_particles(s, state);
  ASSERT_EQ(placed.method, Placement::Method::loose_random);
  EXPECT_DOUBLE_EQ(placed.solid_fraction, loose_solid_fraction);
  const ParticleStore& p = state.particles;
  ASSERT_EQ(p.size(), 3000);
  // the region's volume: segment of radius R - 1.02 r below the top, times L - 2.04 r
  const double r = 0.00053, Rr = s.drum_radius - 1.02 * r, depth = s.drum_depth - 2.04 * r, z = placed.top_height;
  const double area = Rr * Rr * std::acos(-z / Rr) + z * std::sqrt(Rr * Rr - z * z);
  EXPECT_NEAR(3000 * 4.0 / 3.0 * pi * r * r * r / (area * depth), loose_solid_fraction, 1e-9);
  double nearest_sum = 0.0;
  for (int i = 0; i < p.size(); ++i) {
    EXPECT_LE(p.x[i].z - s.center.z, placed.top_height + 1e-12) << "particle " << i;
    const Vec3 rel = p.x[i] - s.center;
    EXPECT_LE(std::hypot(rel.x, rel.z) + r, s.drum_radius);
    EXPECT_LE(std::abs(rel.y) + r, 0.5 * s.drum_depth);
    double nearest = 1e9;
    for (int j = 0; j < p.size(); ++j)
      if (j != i) nearest = std::min(nearest, norm(p.x[i] - p.x[j]));
    ASSERT_GE(nearest, 2.0 * r) << "particle " << i << " overlaps";
    nearest_sum += nearest;
  }
  // random sequential addition at 0.30: the mean nearest-neighbour gap is a fraction of a
  // diameter, and it varies (a jittered lattice would give 2.1 r everywhere)
  const double mean_nearest = nearest_sum / p.size();
  EXPECT_GT(mean_nearest, 2.0 * r);
  EXPECT_LT(mean_nearest, 2.6 * r);
}

TEST(DrumFill, FillTooDenseForTheLoosePlacementUsesTheLattice) {
  // 330 spheres of 1 mm in the 24 mm x 12 mm drum: 0.25 of the drum, 0.37 of the region
  // the loose placement may use (its centres 1.02 r from the walls)
  const DrumSetup s = small_setup({}, with_line(27, "particle_count = 330"));
  State state;
  const Placement placed = place_particles(s, state);
  EXPECT_EQ(placed.method, Placement::Method::lattice);
  EXPECT_EQ(state.particles.size(), 330);
}

// Two types side by side: the first type on the -u side of the split, u = up x axis, the
// split sized by the types' solid volumes (here equal: the vertical plane through the axis).
TEST(DrumFill, SegregatedHalvesSplitTheTypesAcrossTheDrum) {
  std::string text = small_case;
  const std::string types = "[materials.types.red]\nkind = \"particle\"\ndensity_kg_m3 = 1570.0\nyoungs_modulus_pa = 1.0e6\n"
                            "poisson_ratio = 0.25\n[materials.types.blue]\nkind = \"particle\"\ndensity_kg_m3 = 1570.0\n"
                            "youngs_modulus_pa = 1.0e6\npoisson_ratio = 0.25\n";
  const std::string pairs =
      "[materials.pair.red.red]\nrestitution = 0.3\nmu = 0.5\nmu_r = 0.3\n[materials.pair.blue.blue]\nrestitution = 0.3\n"
      "mu = 0.5\nmu_r = 0.3\n[materials.pair.red.blue]\nrestitution = 0.3\nmu = 0.5\nmu_r = 0.3\n"
      "[materials.pair.red.wall]\nrestitution = 0.3\nmu = 0.5\nmu_r = 0.0\n[materials.pair.blue.wall]\nrestitution = 0.3\n"
      "mu = 0.5\nmu_r = 0.0\n";
  const std::string particles = "[particles]\nfractions_by = \"number\"\n[[particles.class]]\ntype = \"red\"\nradius_m = 0.001\n"
                                "fraction = 0.5\n[[particles.class]]\ntype = \"blue\"\nradius_m = 0.001\nfraction = 0.5\n"
                                "[fill]\nparticle_count = 600\narrangement = \"segregated_halves\"\n";
  // the small case with its particle type and pairs replaced by red and blue
  const auto cut = [&](const std::string& from, const std::string& to) {
    const std::size_t a = text.find(from), b = text.find(to);
    text = text.substr(0, a) + text.substr(b);
  };
  cut("[materials.types.particle]", "[materials.types.wall]");
  cut("[materials.pair.particle.particle]", "[particles]");
  cut("[particles]", "[rotation]");
  text.insert(text.find("[rotation]"), pairs + particles);
  text.insert(text.find("[materials.types.wall]"), types);
  const DrumSetup s = small_setup({"drum.inner_diameter_m=0.048", "drum.depth_m=0.02", "timestep.rayleigh_fraction=0.1"}, text);
  State state;
  const Placement placed = place_particles(s, state);
  ASSERT_EQ(placed.method, Placement::Method::loose_random);
  const Vec3 up{0.0, 0.0, 1.0};
  const Vec3 u = cross(up, s.axis);
  const ParticleStore& p = state.particles;
  ASSERT_EQ(p.size(), 600);
  int first = 0;
  const int first_type = std::min(s.classes[0].type, s.classes[1].type);
  for (int i = 0; i < p.size(); ++i) {
    const double across = dot(p.x[i] - s.center, u);
    if (p.type[i] == first_type) {
      ++first;
      EXPECT_LT(across, 1e-3 * s.drum_radius) << "particle " << i;  // the split's numerical grid: R/2000
    } else {
      EXPECT_GT(across, -1e-3 * s.drum_radius) << "particle " << i;
    }
  }
  EXPECT_EQ(first, 300);
}

TEST(DrumFill, SameSeedSamePlacement) {
  const DrumSetup s = small_setup();
  State a, b;
  place_particles(s, a);
  place_particles(s, b);
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (int i = 0; i < a.particles.size(); ++i) EXPECT_EQ(a.particles.x[i], b.particles.x[i]);
  State c;
  place_particles(small_setup({"case.seed=4"}), c);
  double moved = 0.0;
  for (int i = 0; i < c.particles.size(); ++i) moved += norm(c.particles.x[i] - a.particles.x[i]);
  EXPECT_GT(moved, 0.0);  // another seed, another jitter
}

TEST(DrumFill, ClassCountsFollowTheNumberFractions) {
  const std::string two_classes = with_line(25,
                                            "fractions_by = \"number\"\n[[particles.class]]\nradius_m = 0.001\nfraction = 0.25\n"
                                            "[[particles.class]]\nradius_m = 0.0008\nfraction = 0.75");
  // 0.2: the lattice is spaced for the largest radius, so a bidisperse overfill needs room
  const DrumSetup s = small_setup({"fill.fill_fraction=0.2"}, two_classes);
  State state;
  place_particles(s, state);
  std::map<double, int> count;
  for (int i = 0; i < state.particles.size(); ++i) ++count[state.particles.radius[i]];
  ASSERT_EQ(count.size(), 2u);
  const double n = static_cast<double>(s.particle_count);
  // largest-remainder rounding: each count within 1 of fraction * n
  EXPECT_NEAR(count[0.001], 0.25 * n, 1.0);
  EXPECT_NEAR(count[0.0008], 0.75 * n, 1.0);
}

TEST(DrumFill, FillThatDoesNotFitIsRefusedAtTheFillKey) {
  // 5000 spheres of 1 mm hold 2.1e-5 m^3 of solid, 3.9 times the 5.4e-6 m^3 drum: refused by
  // make_setup (before any work) at the fill target's line
  try {
    small_setup({}, with_line(27, "particle_count = 5000"));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 27) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not fit"), std::string::npos) << e.what();
  }
  // a fill that fits is accepted and placed
  const DrumSetup ok = small_setup({}, with_line(27, "particle_count = 300"));
  State state;
  place_particles(ok, state);
  EXPECT_EQ(state.particles.size(), 300);
}

// A "bed" of spheres whose centres are uniformly random (overlaps allowed) below the height
// zc in the drum: its solid fraction is uniform, so its equivalent flat surface (by mass) is
// zc itself, the spheres poking out above balancing the gaps below.
ParticleStore random_bed(const DrumSetup& s, double zc, int n, double r, std::uint64_t seed) {
  Random rng(seed);
  ParticleStore p;
  const double R = s.drum_radius;
  while (p.size() < n) {
    const Vec3 c{rng.uniform(-R, R), rng.uniform(-0.5 * s.drum_depth, 0.5 * s.drum_depth), rng.uniform(-R, zc)};
    if (c.x * c.x + c.z * c.z < (R - r) * (R - r)) p.add(0, r, 1570.0, s.center + c);
  }
  return p;
}

TEST(DrumFill, SettledFillFractionIsTheChordAreaAtTheEquivalentSurface) {
  const DrumSetup s = small_setup({"drum.inner_diameter_m=0.048", "drum.depth_m=0.025", "timestep.rayleigh_fraction=0.1"});
  const double R = s.drum_radius;
  // area below the chord at height z: A = R^2 acos(-z/R) + z sqrt(R^2 - z^2), over pi R^2
  const auto fill_at = [&](double z) { return (R * R * std::acos(-z / R) + z * std::sqrt(R * R - z * z)) / (pi * R * R); };
  for (const double zc : {-0.5 * R, -0.3 * R, 0.0, 0.4 * R}) {
    // 0.5 mm spheres at a solid fraction of about 0.5
    const double r = 0.0005, bulk = fill_at(zc) * pi * R * R * s.drum_depth;
    const int n = static_cast<int>(0.5 * bulk / (4.0 / 3.0 * pi * r * r * r));
    const ParticleStore p = random_bed(s, zc, n, r, 7);
    // the surface to 0.4 r: the column holds about 3,000 spheres, so its solid fraction is
    // known to about 2 % (Poisson), which moves the surface by about 0.15 r (one sigma)
    EXPECT_NEAR(settled_surface_height(s, p), zc, 0.4 * r) << "zc = " << zc;
    EXPECT_NEAR(settled_fill_fraction(s, p), fill_at(zc), 0.01) << "zc = " << zc;
    EXPECT_NEAR(bed_solid_fraction(s, p), n * 4.0 / 3.0 * pi * r * r * r / bulk, 0.01);
  }
  // a stray grain or a grain climbing a wall does not lift the surface (the top 2 % did)
  ParticleStore p = random_bed(s, -0.3 * R, 20000, 0.0005, 8);
  const double before = settled_surface_height(s, p);
  for (int k = 0; k < 400; ++k) p.add(0, 0.0005, 1570.0, s.center + Vec3{R - 0.001, 0.0, 0.2 * R});
  EXPECT_NEAR(settled_surface_height(s, p), before, 1e-12);
  EXPECT_DOUBLE_EQ(settled_fill_fraction(s, ParticleStore{}), 0.0);
}

// A fill-fraction target is met by levelling: the drum is overfilled, settled, and the
// particles above the target level are removed (DrumSetup::level_to_target).
TEST(DrumFill, SettledBedMatchesTheFillTarget) {
  // A realistic (not thin) drum: 40 mm across, 8 particle diameters deep.
  const DrumSetup s = small_setup({"drum.inner_diameter_m=0.04", "drum.depth_m=0.016"});
  testing::TempDir dir("fill");
  RunOptions o;
  o.out_dir = dir.path();
  o.threads = 2;
  o.settle_only = true;
  o.progress = false;
  o.checkpoint_every_s = 0.0;
  run_drum(s, o);
  const auto summary = testing::read_json(dir.path() / "summary.json");
  const double measured = summary.at("fill_fraction").get<double>();
  EXPECT_NEAR(measured, 0.3, 0.03) << s.particle_count << " particles";
  EXPECT_EQ(summary.at("lost_particles").get<int>(), 0);
}

}  // namespace
}  // namespace grancal::drum
