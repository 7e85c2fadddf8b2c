// parse_case / load_case: the examples, defaults, and errors with their file:line:column.
#include "grancal/spec/case.hpp"

#include <cmath>
#include <gtest/gtest.h>

#include "case_test_util.hpp"

namespace grancal::spec {
namespace {

using testing::examples_dir;
using testing::expect_error_at;
using testing::insert_after;
using testing::minimal_case;
using testing::replace_line;

constexpr double exact = 0.0;  // values read from text must come back bit for bit

TEST(CaseExamples, SugarDrumHasTheThesisValues) {
  const CaseSpec c = load_case(examples_dir() / "sugar-drum.toml");
  EXPECT_EQ(c.info.name, "sugar-850um");
  EXPECT_NEAR(c.drum.inner_diameter_m, 0.048, exact);
  EXPECT_NEAR(c.drum.depth_m, 0.025, exact);
  EXPECT_EQ(c.drum.axis, Axis::y);
  EXPECT_EQ(c.drum.walls, WallModel::analytic);
  EXPECT_TRUE(c.drum.back_wall_rotates);
  EXPECT_FALSE(c.drum.front_wall_rotates);
  const MaterialType* sugar = c.materials.find_type("particle");
  ASSERT_NE(sugar, nullptr);
  EXPECT_NEAR(sugar->density_kg_m3, 1570.0, exact);
  EXPECT_NEAR(sugar->youngs_modulus_pa, 4.5e8, exact);
  EXPECT_NEAR(sugar->poisson_ratio, 0.252, exact);
  const PairSpec* pp = c.materials.find_pair("particle", "particle");
  ASSERT_NE(pp, nullptr);
  EXPECT_NEAR(pp->restitution, 0.16, exact);
  EXPECT_NEAR(pp->mu, 0.5, exact);
  EXPECT_NEAR(pp->mu_r, 1.0, exact);
  EXPECT_EQ(c.materials.rolling_model, RollingModel::epsd2);
  EXPECT_FALSE(c.materials.limit_force);
  ASSERT_EQ(c.particles.classes.size(), 1u);
  EXPECT_NEAR(c.particles.classes[0].radius_m, 0.00053, exact);
  EXPECT_EQ(c.fill.target, FillTarget::particle_count);
  EXPECT_EQ(c.fill.particle_count, 12000);
  EXPECT_NEAR(c.rotation.speed_rpm, 30.0, exact);
  EXPECT_NEAR(c.rotation.run_time_s(), 2.0, exact);
  EXPECT_TRUE(c.early_stop.enabled);
  EXPECT_NEAR(c.early_stop.standard_error_deg, 0.5, exact);
  EXPECT_EQ(c.timestep.rule, TimestepRule::explicit_dt);
  EXPECT_NEAR(c.timestep.dt_s, 1e-6, exact);
  EXPECT_EQ(c.info.seed, 15485863u);
  // 12,000 spheres of r 0.53 mm at solid fraction 0.6 fill about 30 % of the drum (DATA.md):
  // N (4/3) pi r^3 / 0.6 / (pi R^2 L)
  const double bulk = 12000 * 4.0 / 3.0 * 3.141592653589793 * std::pow(0.00053, 3) / 0.6;
  EXPECT_NEAR(bulk / c.drum.volume_m3(), 0.275, 0.01);
}

TEST(CaseExamples, GlassBeadsDrumHasTwoColoursSideBySide) {
  const CaseSpec c = load_case(examples_dir() / "glass-beads-drum.toml");
  EXPECT_NEAR(c.drum.inner_diameter_m, 0.241, exact);
  EXPECT_NEAR(c.drum.depth_m, 0.064, exact);
  EXPECT_EQ(c.materials.types.size(), 3u);
  EXPECT_EQ(c.materials.pairs.size(), 5u);  // red-red, blue-blue, red-blue, red-wall, blue-wall
  EXPECT_EQ(c.particles.size_model, SizeModel::discrete);
  EXPECT_EQ(c.particles.basis, FractionBasis::number);
  ASSERT_EQ(c.particles.classes.size(), 2u);
  EXPECT_EQ(c.particles.classes[0].type, "red");  // class order is kept: red at -y
  EXPECT_EQ(c.particles.classes[1].type, "blue");
  EXPECT_NEAR(c.particles.classes[0].radius_m * 2.0, 0.01014, 1e-15);
  EXPECT_NEAR(c.particles.classes[0].fraction, 0.5, exact);
  EXPECT_EQ(c.fill.particle_count, 1200);
  EXPECT_EQ(c.fill.arrangement, Arrangement::segregated_halves);
  EXPECT_NEAR(c.materials.find_pair("blue", "red")->mu, 0.57, exact);
  EXPECT_NEAR(c.rotation.speed_rpm, 20.0, exact);
  // Froude number w^2 R / g at 20 rpm (PHYSICS.md; DATA.md Case 2 gives 0.0539)
  const double w = c.rotation.omega_rad_s();
  EXPECT_NEAR(w * w * c.drum.radius_m() / 9.81, 0.0539, 5e-4);
}

TEST(CaseExamples, QuickDrumUsesARayleighFractionAndDefaults) {
  const CaseSpec c = load_case(examples_dir() / "quick-drum.toml");
  EXPECT_EQ(c.timestep.rule, TimestepRule::rayleigh_fraction);
  EXPECT_NEAR(c.timestep.rayleigh_fraction, 0.25, exact);
  EXPECT_EQ(c.particles.classes.at(0).type, "particle");  // the only particle type
  EXPECT_NEAR(c.materials.find_type("particle")->youngs_modulus_pa, 5e7, exact);
  EXPECT_EQ(c.fill.particle_count, 2000);
  EXPECT_EQ(c.rotation.length, RunLength::revolutions);
  EXPECT_NEAR(c.rotation.run_time_s(), 2.0, 1e-12);  // 1 revolution at 30 rpm, no ramp
}

TEST(CaseExamples, OtherSpeedsOfTheGlassCaseComeByOverride) {
  const CaseSpec c = load_case(examples_dir() / "glass-beads-drum.toml", {"rotation.speed_rpm=80"});
  EXPECT_NEAR(c.rotation.speed_rpm, 80.0, exact);  // below w_c = sqrt(g/R) = 86.2 rpm
}

TEST(CaseDefaults, MinimalCaseGetsDocumentedDefaults) {
  const CaseSpec c = parse_case(minimal_case, "cases/minimal.toml");
  EXPECT_EQ(c.info.name, "minimal");  // the file's stem
  EXPECT_EQ(c.info.seed, 1u);
  EXPECT_EQ(c.drum.axis, Axis::y);
  EXPECT_EQ(c.drum.wall_material, "wall");  // the only wall type
  EXPECT_TRUE(c.drum.back_wall_rotates && c.drum.front_wall_rotates);
  EXPECT_EQ(c.materials.rolling_model, RollingModel::epsd2);
  EXPECT_FALSE(c.materials.limit_force);
  EXPECT_FALSE(c.materials.wall_rolling_relative);
  EXPECT_NEAR(c.fill.solid_fraction, 0.6, exact);
  EXPECT_EQ(c.fill.arrangement, Arrangement::random);
  EXPECT_NEAR(c.rotation.ramp_up_s, 0.0, exact);
  EXPECT_FALSE(c.rotation.allow_supercritical);
  EXPECT_FALSE(c.timestep.force);
  EXPECT_NEAR(c.settling.max_time_s, 1.0, exact);
  EXPECT_NEAR(c.neighbor.skin_m, 0.00053, exact);  // default: the smallest radius
  EXPECT_EQ(c.gravity.acceleration_m_s2, (Vec3{0.0, 0.0, -9.81}));
  EXPECT_NEAR(c.output.vtk_interval_s, 0.0, exact);
  EXPECT_NEAR(c.output.angle_interval_s, 0.01, exact);
  EXPECT_FALSE(c.output.images);
  EXPECT_FALSE(c.early_stop.enabled);
}

TEST(CaseLocations, RecordsKeepWhereTheirValuesWereWritten) {
  const CaseSpec c = parse_case(minimal_case, "case.toml");
  EXPECT_EQ(c.drum.where_inner_diameter.line, 2);
  EXPECT_EQ(c.drum.where_inner_diameter.column, 20);
  EXPECT_EQ(c.rotation.where_speed.line, 33);
  EXPECT_EQ(c.timestep.where.line, 37);
  EXPECT_EQ(c.fill.where_target.line, 30);
  EXPECT_EQ(c.materials.find_pair("particle", "wall")->where.line, 21);
  EXPECT_EQ(c.materials.find_type("wall")->where.line, 11);
  EXPECT_EQ(c.drum.where_inner_diameter.file, "case.toml");
}

TEST(CaseRunTime, RevolutionsIncludeTheLinearRamp) {
  // theta(t) = w T_r / 2 + w (t - T_r) after the ramp; 1 rev at 30 rpm (w = pi rad/s) with
  // T_r = 0.5 s: t = 0.5 + (2 pi - pi/4) / pi = 2.25 s.
  const CaseSpec c = parse_case(replace_line(34, "revolutions = 1\nramp_up_s = 0.5"), "case.toml");
  EXPECT_NEAR(c.rotation.run_time_s(), 2.25, 1e-12);
  // Within the ramp: theta = w t^2 / (2 T_r) -> 0.1 rev with T_r = 2 s: t = sqrt(0.8) s.
  const CaseSpec d = parse_case(replace_line(34, "revolutions = 0.1\nramp_up_s = 2"), "case.toml");
  EXPECT_NEAR(d.rotation.run_time_s(), std::sqrt(0.8), 1e-12);
}

TEST(CaseRunTime, ALaddersStagesEachRunTheRunLengthFromTheSpeedBefore) {
  const CaseSpec c = parse_case(replace_line(34, "revolutions = 1\nramp_up_s = 0.5\nstep_up_rpm = [60, 90]"), "case.toml");
  EXPECT_EQ(c.rotation.stage_rpm(), (std::vector<double>{30.0, 60.0, 90.0}));
  EXPECT_NEAR(c.rotation.stage_time_s(30.0, 0.0), 2.25, 1e-12);  // stage 0 is the plain run
  // 30 -> 60 rpm (pi -> 2 pi rad/s) over 0.5 s turns (pi + 2 pi) 0.5 / 2 = 3 pi / 4; the rest
  // of the revolution at 2 pi rad/s: 0.5 + (2 pi - 3 pi / 4) / (2 pi) = 1.125 s
  EXPECT_NEAR(c.rotation.stage_time_s(60.0, 30.0), 1.125, 1e-12);
  // within the ramp: 0.1 rev from 30 to 90 rpm over 0.5 s: pi t + 2 pi t^2 / (2 0.5) = 0.2 pi
  // -> 2 t^2 + t - 0.2 = 0, t = (-1 + sqrt(2.6)) / 4
  const CaseSpec d = parse_case(replace_line(34, "revolutions = 0.1\nramp_up_s = 0.5\nstep_up_rpm = [90]"), "case.toml");
  EXPECT_NEAR(d.rotation.stage_time_s(90.0, 30.0), (-1.0 + std::sqrt(2.6)) / 4.0, 1e-12);
  // a duration is each stage's duration
  EXPECT_NEAR(parse_case(insert_after(34, "step_up_rpm = [40]"), "case.toml").rotation.stage_time_s(40.0, 30.0), 1.5, exact);
  // round trip through the run folder's case.toml
  EXPECT_EQ(parse_case(to_toml(c), "again.toml").rotation.step_up_rpm, c.rotation.step_up_rpm);
}

TEST(CaseEarlyStop, ALaddersLaterStagesWaitMinAfterStepOrElseMinRotation) {
  const CaseSpec a = parse_case(minimal_case, "case.toml", {"early_stop.standard_error_deg=0.5", "early_stop.min_rotation_s=1"});
  EXPECT_FALSE(a.early_stop.min_after_step_s.has_value());
  EXPECT_EQ(a.early_stop.stage_min_s(0), 1.0);
  EXPECT_EQ(a.early_stop.stage_min_s(2), 1.0);  // absent: each stage as the first
  const CaseSpec b = parse_case(minimal_case, "case.toml",
                                {"early_stop.standard_error_deg=0.5", "early_stop.min_rotation_s=1", "early_stop.min_after_step_s=0.3"});
  EXPECT_EQ(b.early_stop.stage_min_s(0), 1.0);
  EXPECT_EQ(b.early_stop.stage_min_s(1), 0.3);
  EXPECT_EQ(b.early_stop.stage_min_s(4), 0.3);
  EXPECT_THROW(parse_case(minimal_case, "case.toml", {"early_stop.standard_error_deg=0.5", "early_stop.min_after_step_s=-1"}), Error);
}

TEST(CaseEarlyStop, MinCyclesDefaultsToFourAndIsAnIntegerOfAtLeastTwo) {
  const CaseSpec a = parse_case(minimal_case, "case.toml", {"early_stop.standard_error_deg=0.5"});
  EXPECT_EQ(a.early_stop.min_cycles, 4);
  const CaseSpec b = parse_case(minimal_case, "case.toml", {"early_stop.standard_error_deg=0.5", "early_stop.min_cycles=6"});
  EXPECT_EQ(b.early_stop.min_cycles, 6);
  EXPECT_EQ(parse_case(to_toml(b), "again.toml").early_stop.min_cycles, 6);  // the run folder's case.toml
  for (const char* bad : {"early_stop.min_cycles=1", "early_stop.min_cycles=2.5", "early_stop.min_cycles=-3"})
    EXPECT_THROW(parse_case(minimal_case, "case.toml", {"early_stop.standard_error_deg=0.5", bad}), Error) << bad;
}

TEST(CaseErrors, ALaddersSpeedsMustRiseAndStayBelowTheCriticalSpeed) {
  expect_error_at(insert_after(34, "step_up_rpm = [40, 40]"), 35, 15, "the ladder's speeds must rise: 40 rpm follows 40 rpm");
  expect_error_at(insert_after(34, "step_up_rpm = [20]"), 35, 15, "must rise: 20 rpm follows 30 rpm");
  expect_error_at(insert_after(34, "step_up_rpm = [0]"), 35, 15, "> 0");
  // n_c = 60/(2 pi) sqrt(9.81 / 0.024) = 193 rpm
  expect_error_at(insert_after(34, "step_up_rpm = [100, 250]"), 35, 15, "the ladder's 250 rpm is above this drum's critical speed");
}

TEST(CaseErrors, UnknownKeySuggestsTheClosestKey) {
  expect_error_at(insert_after(3, "inner_diamter_m = 0.05"), 4, 1,
                  "unknown key 'drum.inner_diamter_m' (did you mean 'drum.inner_diameter_m'?)");
  expect_error_at(insert_after(40, "[outputs]\nimages = true"), 41, 2, "unknown key 'outputs'");
  expect_error_at(insert_after(40, "[outputs]\nimages = true"), 41, 2, "did you mean 'output'");
  // The unused alternative of an exactly-one-of group is still suggested.
  expect_error_at(replace_line(30, "particle_cont = 100"), 30, 1, "did you mean 'fill.particle_count'");
  expect_error_at(replace_line(37, "dt = 1e-6"), 37, 1, "unknown key 'timestep.dt' (did you mean 'timestep.dt_s'?)");
  expect_error_at(replace_line(2, "inner_diamter_m = 0.048"), 2, 1, "did you mean 'drum.inner_diameter_m'");
}

TEST(CaseErrors, WrongTypeNamesExpectedAndGiven) {
  expect_error_at(replace_line(7, "density_kg_m3 = \"heavy\""), 7, 17,
                  "'materials.types.particle.density_kg_m3': expected a number, got a string");
  expect_error_at(replace_line(33, "speed_rpm = [30]"), 33, 13, "expected a number, got an array");
  expect_error_at(insert_after(40, "[output]\nimages = 1"), 42, 10, "expected a boolean");
  expect_error_at(replace_line(1, "drum = 3"), 1, 8, "expected a table, got an integer");
}

TEST(CaseErrors, OutOfRangeValues) {
  expect_error_at(replace_line(17, "restitution = 1.5"), 17, 15, "expected a number in (0, 1], got 1.5");
  expect_error_at(replace_line(17, "restitution = 0"), 17, 15, "(0, 1]");
  expect_error_at(replace_line(9, "poisson_ratio = 0.5"), 9, 17, "(-1, 0.5)");
  expect_error_at(replace_line(8, "youngs_modulus_pa = -4.5e8"), 8, 21, "> 0");
  expect_error_at(replace_line(8, "youngs_modulus_pa = nan"), 8, 21, "finite");
  expect_error_at(replace_line(7, "density_kg_m3 = inf"), 7, 17, "finite");
  expect_error_at(replace_line(27, "radius_m = 0"), 27, 12, "> 0");
  expect_error_at(replace_line(18, "mu = -0.1"), 18, 6, ">= 0");
  expect_error_at(replace_line(30, "fill_fraction = 1.0"), 30, 17, "(0, 1)");
  expect_error_at(replace_line(6, "kind = \"solid\""), 6, 8, "expected \"particle\" or \"wall\", got \"solid\"");
}

TEST(CaseErrors, MissingRequiredPointsAtTheTable) {
  expect_error_at(replace_line(2, ""), 1, 1, "missing required key 'drum.inner_diameter_m'");
  expect_error_at(replace_line(19, ""), 16, 1, "missing required key 'materials.pair.particle.particle.mu_r'");
  // A missing table has no line of its own: the error names the file.
  expect_error_at(minimal_case.substr(0, minimal_case.find("[settling]")), 0, 0,
                  "missing required table [settling]");
}

TEST(CaseErrors, ExactlyOneOfIsEnforced) {
  expect_error_at(insert_after(30, "particle_count = 100"), 31, 18,
                  "give exactly one of fill_fraction, bulk_volume_m3, mass_kg or particle_count");
  expect_error_at(replace_line(30, ""), 29, 1, "[fill] needs exactly one of");
  expect_error_at(insert_after(34, "revolutions = 2"), 35, 15, "exactly one of revolutions or duration_s");
  expect_error_at(insert_after(37, "rayleigh_fraction = 0.2"), 38, 21, "exactly one of dt_s or rayleigh_fraction");
  expect_error_at(replace_line(27, ""), 26, 1, "[particles] needs exactly one of radius_m, class or sieve");
}

TEST(CaseErrors, SolidFractionOnlyWithVolumeTargets) {
  expect_error_at(replace_line(30, "mass_kg = 0.01\nsolid_fraction = 0.5"), 31, 18,
                  "only used with fill_fraction or bulk_volume_m3");
}

TEST(CaseErrors, SyntaxErrorsCarryTheirLine) {
  expect_error_at(replace_line(18, "mu = = 0.5"), 18, 0, "TOML syntax error");
}

TEST(CaseErrors, CriticalSpeedNeedsTheExplicitFlag) {
  // w_c = sqrt(g / R) = sqrt(9.81 / 0.024) = 20.2 rad/s = 193 rpm (thesis equation 31)
  expect_error_at(replace_line(33, "speed_rpm = 200"), 33, 13, "critical speed 193");
  const CaseSpec c = parse_case(replace_line(33, "speed_rpm = 200\nallow_supercritical = true"), "case.toml");
  EXPECT_NEAR(c.rotation.speed_rpm, 200.0, exact);
}

TEST(CaseErrors, GravityAlongTheDrumAxisIsRejected) {
  expect_error_at(insert_after(40, "[gravity]\nacceleration_m_s2 = [0, -9.81, 0]"), 42, 21,
                  "component across the drum axis");
}

TEST(CaseErrors, WallTypesTakeNoDensity) {
  expect_error_at(insert_after(12, "density_kg_m3 = 7800"), 13, 17, "walls have infinite mass");
}

TEST(CaseLoad, MissingFileIsAnInputError) {
  try {
    load_case(examples_dir() / "no-such-case.toml");
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open the case file"), std::string::npos);
  }
}

}  // namespace
}  // namespace grancal::spec
