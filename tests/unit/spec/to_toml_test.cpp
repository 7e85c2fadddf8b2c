// to_toml: the effective case written back parses to the same records.
#include <gtest/gtest.h>

#include "case_test_util.hpp"
#include "grancal/spec/case.hpp"

namespace grancal::spec {
namespace {

using testing::examples_dir;
using testing::minimal_case;
using testing::replace_line;

void expect_round_trip(const CaseSpec& original) {
  const std::string text = to_toml(original);
  const CaseSpec again = parse_case(text, "/run/case.toml");
  EXPECT_TRUE(again == original) << text;
  EXPECT_EQ(to_toml(again), text);  // and the text is a fixed point
}

TEST(CaseToToml, ExamplesRoundTrip) {
  for (const char* name : {"sugar-drum.toml", "glass-beads-drum.toml", "quick-drum.toml"}) {
    SCOPED_TRACE(name);
    expect_round_trip(load_case(examples_dir() / name));
  }
}

TEST(CaseToToml, OverriddenValuesAreWrittenBack) {
  const CaseSpec c = parse_case(minimal_case, "case.toml",
                                {"materials.pair.particle.particle.mu=0.75", "rotation.speed_rpm=12.5"});
  const std::string text = to_toml(c);
  EXPECT_NE(text.find("[materials.pair.particle.particle]\nrestitution = 0.16\nmu = 0.75\n"), std::string::npos) << text;
  EXPECT_NE(text.find("speed_rpm = 12.5\n"), std::string::npos) << text;
  expect_round_trip(c);
}

TEST(CaseToToml, EveryVariantRoundTrips) {
  const std::string sieve =
      "type = \"particle\"\n[particles.sieve]\nopenings_m = [0.00085, 0.001, 0.00118]\n"
      "retained_mass_fraction = [0.4, 0.6]";
  expect_round_trip(parse_case(replace_line(27, sieve), "case.toml"));
  const std::string classes =
      "fractions_by = \"mass\"\n[[particles.class]]\nradius_m = 0.0005\nfraction = 0.3333\n"
      "[[particles.class]]\nradius_m = 0.0008\nfraction = 0.6666";
  expect_round_trip(parse_case(replace_line(27, classes), "case.toml"));
  const std::string meshes =
      "walls = \"mesh\"\n[[drum.mesh]]\nfile = \"meshes/Drum \\\"A\\\".stl\"\nrotates_with_drum = true\n"
      "scale = 0.001\nrotate_axis = [1, 0, 0]\nrotate_angle_deg = 90\ntranslate_m = [0, 1e-3, 0]";
  expect_round_trip(parse_case(replace_line(4, meshes), "/cases/a.toml"));
  expect_round_trip(parse_case(minimal_case, "case.toml",
                               {"fill.fill_fraction=0.1", "timestep.dt_s=3e-7", "early_stop.standard_error_deg=0.1",
                                "early_stop.min_rotation_s=1", "early_stop.min_after_step_s=0.25", "case.description=\"tab\there\"", "rotation.ramp_up_s=0.25",
                                "materials.limit_force=true", "materials.wall_rolling_relative=true"}));
  const std::string by_mass = replace_line(30, "mass_kg = 0.0125");
  expect_round_trip(parse_case(by_mass, "case.toml", {"rotation.duration_s=0.3"}));
  expect_round_trip(parse_case(replace_line(30, "bulk_volume_m3 = 12.5e-6\nsolid_fraction = 0.58"), "case.toml"));
}

TEST(CaseToToml, ValuesAreWrittenExactly) {
  const CaseSpec c = parse_case(minimal_case, "case.toml", {"materials.pair.particle.particle.mu=0.1234567890123456789"});
  const CaseSpec again = parse_case(to_toml(c), "case.toml");
  EXPECT_EQ(again.materials.pairs[0].mu, c.materials.pairs[0].mu);  // bit for bit
}

}  // namespace
}  // namespace grancal::spec
