// Type pairs (symmetric, complete), size distributions, sieve tables and mesh walls.
#include <cmath>
#include <gtest/gtest.h>

#include "case_test_util.hpp"
#include "grancal/spec/case.hpp"

namespace grancal::spec {
namespace {

using testing::expect_error_at;
using testing::insert_after;
using testing::minimal_case;
using testing::replace_line;

constexpr double exact = 0.0;

TEST(CasePairs, EitherOrderNamesTheSamePair) {
  const CaseSpec c = parse_case(replace_line(21, "[materials.pair.wall.particle]"), "case.toml");
  ASSERT_EQ(c.materials.pairs.size(), 2u);
  EXPECT_EQ(c.materials.pairs[1].a, "particle");  // stored with a <= b
  EXPECT_EQ(c.materials.pairs[1].b, "wall");
  EXPECT_EQ(c.materials.find_pair("wall", "particle"), c.materials.find_pair("particle", "wall"));
}

TEST(CasePairs, DefiningBothOrdersIsAnError) {
  expect_error_at(insert_after(24, "[materials.pair.wall.particle]\nrestitution = 0.2\nmu = 0.1\nmu_r = 0"), 25, 1,
                  "pair wall.particle is defined twice (also at case.toml:21:1)");
}

TEST(CasePairs, EveryPairThatCanTouchMustBeDefined) {
  std::string text = minimal_case;
  const auto begin = text.find("[materials.pair.particle.wall]");
  text.erase(begin, text.find("[particles]") - begin);
  expect_error_at(text, 5, 1, "missing [materials.pair.particle.wall]");
}

TEST(CasePairs, UnknownTypesAndWallPairsAreErrors) {
  expect_error_at(replace_line(21, "[materials.pair.particle.steel]"), 21, 1, "'steel' is not a material type");
  expect_error_at(insert_after(24, "[materials.pair.wall.wall]\nrestitution = 0.2\nmu = 0.1\nmu_r = 0"), 25, 1,
                  "two wall types never touch");
  expect_error_at(replace_line(16, "[materials.pair.particle]"), 18, 1,
                  "expected a table, got a float (pairs are written [materials.pair.TYPE_A.TYPE_B])");
}

TEST(CasePairs, RollingFrictionMayBeOmittedOnlyWithoutARollingModel) {
  const std::string no_mu_r = replace_line(19, "", replace_line(24, ""));
  expect_error_at(no_mu_r, 16, 1, "missing required key 'materials.pair.particle.particle.mu_r'");
  const CaseSpec c = parse_case(insert_after(4, "[materials]\nrolling_model = \"none\"", no_mu_r), "case.toml");
  EXPECT_EQ(c.materials.rolling_model, RollingModel::none);
  EXPECT_NEAR(c.materials.pairs[0].mu_r, 0.0, exact);
}

TEST(CaseTypes, UnusedTypesAreErrors) {
  expect_error_at(insert_after(15, "[materials.types.glass]\nkind = \"particle\"\ndensity_kg_m3 = 2500\n"
                                   "youngs_modulus_pa = 5e10\npoisson_ratio = 0.25"),
                  31, 1, "[particles] must name its particle type with type = \"...\" (2 particle types");
  expect_error_at(insert_after(32, "type = \"glass\"",
                               insert_after(15, "[materials.types.glass]\nkind = \"particle\"\n"
                                                "density_kg_m3 = 2500\nyoungs_modulus_pa = 5e10\npoisson_ratio = 0.25")),
                  5, 1, "material type 'particle' is defined but not used by [particles]");
}

TEST(CaseTypes, TypeNamedByParticlesMustBeAParticleType) {
  expect_error_at(insert_after(27, "type = \"wall\""), 28, 8, "'wall' is not a particle type");
}

TEST(CaseSizes, DiscreteDistributionByMass) {
  const std::string classes =
      "fractions_by = \"mass\"\n"
      "[[particles.class]]\nradius_m = 0.0005\nfraction = 0.2995\n"
      "[[particles.class]]\nradius_m = 0.0008\nfraction = 0.7\n";
  const CaseSpec c = parse_case(replace_line(27, classes), "case.toml");
  EXPECT_EQ(c.particles.size_model, SizeModel::discrete);
  EXPECT_EQ(c.particles.basis, FractionBasis::mass);
  ASSERT_EQ(c.particles.classes.size(), 2u);
  // fractions within 1e-3 of summing to 1 are rescaled: f_i / sum
  EXPECT_NEAR(c.particles.classes[0].fraction, 0.2995 / 0.9995, 1e-15);
  EXPECT_NEAR(c.particles.classes[0].fraction + c.particles.classes[1].fraction, 1.0, 1e-15);
  EXPECT_NEAR(c.particles.min_radius_m(), 0.0005, exact);
  EXPECT_NEAR(c.particles.max_radius_m(), 0.0008, exact);
  EXPECT_EQ(c.particles.classes[1].where.line, 31);  // its [[particles.class]] header

  expect_error_at(replace_line(27, "fractions_by = \"mass\"\n[[particles.class]]\nradius_m = 0.0005\nfraction = 0.9"),
                  26, 1, "the fractions of [particles] sum to 0.9, expected 1");
  expect_error_at(replace_line(27, "[[particles.class]]\nradius_m = 0.0005\nfraction = 1"), 26, 1,
                  "missing required key 'particles.fractions_by'");
}

TEST(CaseSizes, SieveTableMapsClassesToGeometricMeanRadii) {
  const std::string sieve =
      "[particles.sieve]\n"
      "openings_m = [0.00085, 0.001, 0.00118, 0.0014]\n"
      "retained_mass_fraction = [0.2, 0.5, 0.3]\n";
  const CaseSpec c = parse_case(replace_line(27, sieve), "case.toml");
  EXPECT_EQ(c.particles.size_model, SizeModel::sieve);
  EXPECT_EQ(c.particles.basis, FractionBasis::mass);
  ASSERT_EQ(c.particles.classes.size(), 3u);
  // class i between openings a_i and a_(i+1): r_i = sqrt(a_i a_(i+1)) / 2
  EXPECT_NEAR(c.particles.classes[0].radius_m, 0.5 * std::sqrt(0.00085 * 0.001), 1e-18);
  EXPECT_NEAR(c.particles.classes[2].radius_m, 0.5 * std::sqrt(0.00118 * 0.0014), 1e-18);
  EXPECT_NEAR(c.particles.classes[1].fraction, 0.5, 1e-15);
  EXPECT_EQ(c.particles.classes[0].type, "particle");

  expect_error_at(replace_line(27, "[particles.sieve]\nopenings_m = [0.001, 0.00085]\nretained_mass_fraction = [1]"),
                  28, 14, "strictly ascending");
  expect_error_at(replace_line(27, "[particles.sieve]\nopenings_m = [0.00085, 0.001]\nretained_mass_fraction = [0.5, 0.5]"),
                  29, 26, "expected 1 fractions");
}

const std::string mesh_drum =
    "walls = \"mesh\"\n"                                  // 4
    "[[drum.mesh]]\n"                                     // 5
    "file = \"meshes/Drum.stl\"\n"                        // 6
    "rotates_with_drum = true\n"                          // 7
    "[[drum.mesh]]\n"                                     // 8
    "file = \"meshes/Glass.stl\"\n"                       // 9
    "scale = 0.001\n"                                     // 10
    "rotate_axis = [1, 0, 0]\n"                           // 11
    "rotate_angle_deg = 90\n"                             // 12
    "translate_m = [0, 0.0125, 0]\n"                      // 13
    "rotates_with_drum = false\n"                         // 14
    "material = \"wall\"";                                // 15

TEST(CaseMeshes, MeshWallsResolveAgainstTheCaseFolder) {
  const CaseSpec c = parse_case(replace_line(4, mesh_drum), "/data/cases/drum.toml");
  EXPECT_EQ(c.drum.walls, WallModel::mesh);
  ASSERT_EQ(c.drum.meshes.size(), 2u);
  EXPECT_EQ(c.drum.meshes[0].file, std::filesystem::path("/data/cases/meshes/Drum.stl"));
  EXPECT_EQ(c.drum.meshes[0].name, "Drum");
  EXPECT_TRUE(c.drum.meshes[0].rotates_with_drum);
  EXPECT_EQ(c.drum.meshes[0].material, "wall");  // the only wall type
  EXPECT_NEAR(c.drum.meshes[0].scale, 1.0, exact);
  EXPECT_FALSE(c.drum.meshes[1].rotates_with_drum);
  EXPECT_NEAR(c.drum.meshes[1].scale, 0.001, exact);
  EXPECT_EQ(c.drum.meshes[1].rotate_axis, (Vec3{1.0, 0.0, 0.0}));
  EXPECT_NEAR(c.drum.meshes[1].rotate_angle_deg, 90.0, exact);
  EXPECT_EQ(c.drum.meshes[1].translate_m, (Vec3{0.0, 0.0125, 0.0}));
  EXPECT_EQ(c.drum.meshes[1].where_file.line, 9);
  EXPECT_EQ(c.drum.meshes[1].where_file.column, 8);
}

TEST(CaseMeshes, MeshErrors) {
  expect_error_at(replace_line(4, replace_line(4, "", mesh_drum)), 5, 1,
                  "missing required key 'drum.mesh[0].rotates_with_drum'");
  expect_error_at(replace_line(4, "walls = \"mesh\""), 1, 1, "needs at least one [[drum.mesh]]");
  expect_error_at(replace_line(4, "[[drum.mesh]]\nfile = \"a.stl\"\nrotates_with_drum = true"), 4, 1,
                  "[[drum.mesh]] is only used with walls = \"mesh\"");
  expect_error_at(replace_line(4, replace_line(8, "rotate_axis = [0, 0]", mesh_drum)), 11, 15,
                  "expected an array of 3 numbers");
}

}  // namespace
}  // namespace grancal::spec
