// Filling: lattice placement (count, no overlap, inside the drum, class counts, seeded) and
// the settled fill fraction estimator (chord area of the drum cross-section).
#include <cmath>
#include <gtest/gtest.h>
#include <map>
#include <string>

#include "drum_test_util.hpp"
#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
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
  // the lowest sites are used: the bed starts in the lower half of the drum (z < centre + R/2)
  for (int i = 0; i < p.size(); ++i) EXPECT_LT(p.x[i].z, s.center.z + 0.5 * s.drum_radius);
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

// A "bed" whose particle tops all lie at height z above the axis.
ParticleStore flat_bed(const DrumSetup& s, double z) {
  ParticleStore p;
  for (int i = 0; i < 200; ++i) {
    const double u = -0.008 + 0.00008 * i;
    p.add(0, 0.001, 1570.0, s.center + Vec3{u, 0.0, z - 0.001});
  }
  return p;
}

TEST(DrumFill, SettledFillFractionIsTheChordArea) {
  const DrumSetup s = small_setup();
  const double R = s.drum_radius;
  // area below the chord at height z: A = R^2 acos(-z/R) + z sqrt(R^2 - z^2), over pi R^2
  EXPECT_NEAR(settled_fill_fraction(s, flat_bed(s, 0.0)), 0.5, 1e-12);
  EXPECT_NEAR(settled_fill_fraction(s, flat_bed(s, -0.5 * R)), 1.0 / 3.0 - std::sqrt(3.0) / (4.0 * pi), 1e-12);
  EXPECT_NEAR(settled_fill_fraction(s, flat_bed(s, 0.5 * R)), 2.0 / 3.0 + std::sqrt(3.0) / (4.0 * pi), 1e-12);
  EXPECT_NEAR(settled_fill_fraction(s, flat_bed(s, 2.0 * R)), 1.0, 1e-12);  // clamped at the top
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
