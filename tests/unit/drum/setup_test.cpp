// Case -> engine set-up: the particle count from the fill target, the drum quantities, the
// --set overrides, and the bad inputs refused (with file:line) before any simulation work.
#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <string>

#include "drum_test_util.hpp"
#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/drum/setup.hpp"
#include "grancal/drum/speed_ladder.hpp"
#include "grancal/mesh/drum_mesh.hpp"
#include "grancal/mesh/stl.hpp"
#include "grancal/spec/case.hpp"

namespace grancal::drum {
namespace {

using testing::small_case;
using testing::small_setup;

// small_case with line `line` (1-based) replaced by `text`.
std::string replace_line(int line, const std::string& text, const std::string& base = small_case) {
  std::string out;
  int n = 0;
  std::size_t start = 0;
  while (start < base.size()) {
    const std::size_t end = base.find('\n', start);
    ++n;
    out += (n == line ? text : base.substr(start, end - start)) + "\n";
    start = end + 1;
  }
  return out;
}

// Runs f, expects an InputError at `file:line`, and a message holding `fragment`.
template <typename F>
void expect_input_error(F f, const std::string& file, int line, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "expected an InputError at " << file << ":" << line;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, file) << e.what();
    EXPECT_EQ(e.where().line, line) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(file + ":" + std::to_string(line)), std::string::npos) << e.what();
  }
}

TEST(DrumSetup, ParticleCountFromFillFraction) {
  // n = f pi R^2 L phi_s / (4/3 pi r^3), rounded (setup.cpp; solid fraction default 0.6), then
  // overfilled by DrumSetup::overfill_factor: the bed is levelled to the target after settling
  const DrumSetup s = small_setup();
  auto placed = [](double n) { return static_cast<std::int64_t>(std::ceil(DrumSetup::overfill_factor * static_cast<double>(std::llround(n)))); };
  const double n = 0.3 * pi * 0.012 * 0.012 * 0.012 * 0.6 / (4.0 / 3.0 * pi * 1e-9);
  EXPECT_TRUE(s.level_to_target);
  EXPECT_DOUBLE_EQ(s.target_fill_fraction, 0.3);
  EXPECT_EQ(s.particle_count, placed(n));
  EXPECT_GT(s.particle_count, 200);  // the tests rely on "a few hundred"
  EXPECT_LT(s.particle_count, 450);
  const DrumSetup dense = small_setup({"fill.solid_fraction=0.5"});
  EXPECT_EQ(dense.particle_count, placed(0.3 * pi * 0.012 * 0.012 * 0.012 * 0.5 / (4.0 / 3.0 * pi * 1e-9)));
}

TEST(DrumSetup, DrumQuantities) {
  const DrumSetup s = small_setup();
  EXPECT_DOUBLE_EQ(s.drum_radius, 0.012);
  EXPECT_DOUBLE_EQ(s.drum_depth, 0.012);
  // w = 2 pi n / 60; critical speed n_c = 60/(2 pi) sqrt(g/R) (thesis eq. 31); Fr = w^2 R / g
  const double omega = 2.0 * pi * 50.0 / 60.0;
  EXPECT_NEAR(s.omega, omega, 1e-12);
  EXPECT_NEAR(s.critical_rpm, 60.0 / (2.0 * pi) * std::sqrt(9.81 / 0.012), 1e-9);
  EXPECT_NEAR(s.froude, omega * omega * 0.012 / 9.81, 1e-12);
  // dt = 0.2 t_R with t_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766), G = Y / (2 (1 + nu)) (thesis eqs. 21-22)
  const double G = 1e6 / (2.0 * 1.25);
  const double t_r = pi * 0.001 * std::sqrt(1570.0 / G) / (0.1631 * 0.25 + 0.8766);
  EXPECT_NEAR(s.timestep.rayleigh_time, t_r, 1e-9 * t_r);
  EXPECT_NEAR(s.timestep.dt, 0.2 * t_r, 1e-9 * t_r);
  EXPECT_NEAR(s.rotation_time, 0.3, 1e-12);
  // analytic walls: back and front planes and the side, all turning
  EXPECT_EQ(s.scene.planes.size(), 2u);
  EXPECT_EQ(s.scene.cylinders.size(), 1u);
  EXPECT_EQ(s.rotating_walls.size(), 3u);
}

// Every turning wall moves as the drum does, v = (omega axis) x (p - centre): the front end
// wall faces -axis and spins about its own normal, so its rate must be -omega. (It was
// +omega until the LIGGGHTS side-by-side, whose static plate is at -L/2, showed the bed
// slipping.) The drive torque is the bed's torque about the drum axis, with the sign the
// drive must supply, whichever way a wall faces.
TEST(DrumSetup, EndWallsTurnWithTheDrumAndTheDriveTorqueIsAboutItsAxis) {
  const DrumSetup s = small_setup();  // both end walls turn (the default)
  const Model m = rotating_model(s);
  const double t = 10.0;              // after any ramp
  const Vec3 drum_omega = s.axis * s.omega;
  const Vec3 across = std::abs(s.axis.x) < 0.9 ? cross(s.axis, Vec3{1, 0, 0}) : cross(s.axis, Vec3{0, 0, 1});
  ASSERT_EQ(m.planes.size(), 2u);
  for (const PlaneWall& w : m.planes) {
    const Vec3 p = w.point + across * 0.005;  // a point on the end wall
    const Vec3 wall_v = cross(w.normal * w.spin.omega_at(t), p - w.point);
    const Vec3 drum_v = cross(drum_omega, p - s.center);
    EXPECT_NEAR(norm(wall_v - drum_v), 0.0, 1e-12 * norm(drum_v));
    EXPECT_GT(norm(drum_v), 0.0);
  }
  ASSERT_EQ(m.cylinders.size(), 1u);
  EXPECT_NEAR(norm(m.cylinders[0].axis * m.cylinders[0].spin.omega_at(t) - drum_omega), 0.0, 1e-12);

  // the bed pulls each of the 3 turning walls back with 1 N m about the axis: drive 3 N m
  std::vector<WallLoad> loads(static_cast<std::size_t>(m.wall_count()));
  for (WallLoad& l : loads) l.torque = s.axis * -1.0;
  EXPECT_NEAR(drive_torque(s, loads), 3.0, 1e-12);
  // a static front wall carries no drive torque
  const DrumSetup static_front = small_setup({"drum.front_wall_rotates=false"});
  EXPECT_NEAR(drive_torque(static_front, loads), 2.0, 1e-12);
}

// One "front" everywhere: the analytic front wall is the end wall at -L/2 (facing +axis),
// the end snapshot.png and paraview.py look from and mesh drum --open-front leaves open;
// front_wall_rotates = false stops that wall and no other.
TEST(DrumSetup, TheFrontWallIsAtMinusHalfTheDepth) {
  const DrumSetup s = small_setup({"drum.front_wall_rotates=false"});
  ASSERT_EQ(s.wall_names.size(), 3u);
  ASSERT_EQ(s.scene.planes.size(), 2u);
  const PlaneWall& back = s.scene.planes[0];
  const PlaneWall& front = s.scene.planes[1];
  EXPECT_EQ(s.wall_names[1], "front");
  EXPECT_NEAR(dot(front.point - s.center, s.axis), -0.5 * s.drum_depth, 1e-15);
  EXPECT_NEAR(dot(front.normal, s.axis), 1.0, 1e-15);
  EXPECT_NEAR(dot(back.point - s.center, s.axis), 0.5 * s.drum_depth, 1e-15);
  EXPECT_DOUBLE_EQ(front.spin.omega_at(10.0), 0.0);
  EXPECT_NE(back.spin.omega_at(10.0), 0.0);
  EXPECT_EQ(s.rotating_walls, (std::vector<int>{0, 2}));
}

TEST(DrumSetup, SetOverridesReachTheEngineModel) {
  const DrumSetup s = small_setup({"rotation.speed_rpm=20", "materials.pair.particle.particle.mu=0.7",
                                   "materials.pair.wall.particle.restitution=0.6"});
  EXPECT_NEAR(s.omega, 2.0 * pi * 20.0 / 60.0, 1e-12);
  bool pp = false, pw = false;
  for (const SceneSpec::Pair& p : s.scene.pairs) {
    const bool both_particle = s.type_names[p.a] == "particle" && s.type_names[p.b] == "particle";
    if (both_particle) {
      pp = true;
      EXPECT_DOUBLE_EQ(p.coefficients.mu, 0.7);
      EXPECT_DOUBLE_EQ(p.coefficients.restitution, 0.3);
    } else {
      pw = true;
      EXPECT_DOUBLE_EQ(p.coefficients.mu, 0.5);
      EXPECT_DOUBLE_EQ(p.coefficients.restitution, 0.6);
    }
  }
  EXPECT_TRUE(pp && pw);
}

TEST(DrumSetup, ParseErrorNamesFileAndLine) {
  expect_input_error([] { small_setup({}, replace_line(18, "mu = \"high\"")); }, "tiny.toml", 18, "mu");
  expect_input_error([] { small_setup({}, replace_line(30, "duration_ss = 0.3")); }, "tiny.toml", 30, "did you mean");
  expect_input_error([] { small_setup({}, replace_line(17, "restitution = 1.5")); }, "tiny.toml", 17, "restitution");
}

TEST(DrumSetup, BadOverrideIsAnError) {
  EXPECT_THROW(small_setup({"rotation.speed_rpmm=20"}), InputError);
  EXPECT_THROW(small_setup({"fill.particle_count=100"}), InputError);  // fill_fraction is already set
}

TEST(DrumSetup, SupercriticalSpeedRefusedWithoutTheFlag) {
  // n_c = 60/(2 pi) sqrt(9.81/0.012) = 273.0 rpm
  expect_input_error([] { small_setup({}, replace_line(29, "speed_rpm = 300")); }, "tiny.toml", 29, "critical");
  const DrumSetup s = small_setup({"rotation.allow_supercritical=true", "timestep.rayleigh_fraction=0.15"},
                                  replace_line(29, "speed_rpm = 300"));  // faster wall: shorter impacts, smaller dt
  EXPECT_GT(s.froude, 1.0);
}

TEST(DrumSetup, TimestepRefusedByTheEngineChecks) {
  // dt = 5e-4 s is 2.3 times the Rayleigh time (~2.1e-4 s)
  expect_input_error([] { small_setup({}, replace_line(32, "dt_s = 5e-4")); }, "tiny.toml", 32, "Rayleigh");
  const DrumSetup forced = small_setup({"timestep.force=true"}, replace_line(32, "dt_s = 5e-4"));
  EXPECT_DOUBLE_EQ(forced.timestep.dt, 5e-4);
}

TEST(DrumSetup, MissingMeshFileRefused) {
  const std::string mesh_case = replace_line(6, "depth_m = 0.012\nwalls = \"mesh\"\n[[drum.mesh]]\nfile = \"no-such-drum.stl\"\n"
                                                "rotates_with_drum = true");
  testing::TempDir dir("missing-mesh");
  const std::string name = (dir.path() / "m.toml").string();
  expect_input_error([&] { small_setup({}, mesh_case, name); }, name, 9, "mesh file not found");
}

// The small case with a turning 72-segment mesh drum of its size, written to dir/drum.stl.
std::string small_mesh_drum_case(const std::filesystem::path& dir) {
  mesh::DrumSpec d;
  d.diameter = 0.024;
  d.depth = 0.012;
  mesh::write_stl(dir / "drum.stl", mesh::make_drum(d, false).shell, mesh::StlFormat::binary);
  return replace_line(6, "depth_m = 0.012\nwalls = \"mesh\"\n[[drum.mesh]]\nfile = \"drum.stl\"\nrotates_with_drum = true");
}

TEST(DrumSetup, MeshDrumBuildsMeshWalls) {
  testing::TempDir dir("mesh");
  const std::string mesh_case = small_mesh_drum_case(dir.path());
  const DrumSetup s = small_setup({}, mesh_case, (dir.path() / "m.toml").string());
  EXPECT_TRUE(s.scene.planes.empty());
  EXPECT_TRUE(s.scene.cylinders.empty());
  ASSERT_EQ(s.scene.meshes.size(), 1u);
  EXPECT_EQ(s.rotating_walls, std::vector<int>{0});
  EXPECT_NEAR(s.wall_facet_deg, 360.0 / mesh::default_drum_segments(), 1e-4);  // 72 segments: 5 deg (float32 STL)
  EXPECT_TRUE(std::isnan(small_setup().wall_facet_deg));                          // analytic walls
}

TEST(SpeedLadder, EachStageTurnsTheWallsOnFromTheStageBefore) {
  const DrumSetup s = small_setup({"rotation.step_up_rpm=[100, 150]", "rotation.ramp_up_s=0.05"});
  EXPECT_EQ(s.stage_rpm, (std::vector<double>{50.0, 100.0, 150.0}));
  EXPECT_EQ(s.stage_cap_s, (std::vector<double>{0.3, 0.3, 0.3}));  // duration_s: per stage
  EXPECT_DOUBLE_EQ(s.rotation_time, 0.9);
  const double w = 2.0 * pi * 50.0 / 60.0;
  const std::vector<double> starts{0.0, 0.4, 0.8};
  const SceneSpec one = stage_scene(s, std::span(starts).first(2));
  const SceneSpec two = stage_scene(s, starts);
  const Spin& side0 = s.scene.cylinders[0].spin;
  const Spin& side1 = one.cylinders[0].spin;
  const Spin& side2 = two.cylinders[0].spin;
  EXPECT_DOUBLE_EQ(side0.omega_at(0.4), w);
  EXPECT_DOUBLE_EQ(side1.omega_at(0.4), w);  // the step starts where stage 0 is
  EXPECT_DOUBLE_EQ(side1.omega_at(0.425), 1.5 * w);
  EXPECT_DOUBLE_EQ(side1.omega_at(0.7), 2.0 * w);
  EXPECT_DOUBLE_EQ(side2.omega_at(0.8), 2.0 * w);
  EXPECT_DOUBLE_EQ(side2.omega_at(0.9), 3.0 * w);
  // the back wall faces -axis and turns at -omega about its normal; the front as it does in stage 0
  EXPECT_DOUBLE_EQ(two.planes[0].spin.omega_at(0.9), -3.0 * w);
  EXPECT_DOUBLE_EQ(two.planes[1].spin.omega_at(0.9), 3.0 * s.scene.planes[1].spin.omega_at(0.3));
  EXPECT_THROW(stage_scene(s, std::vector<double>{0.0, 0.4, 0.8, 1.2}), Error);  // three stages only
  EXPECT_THROW(stage_scene(s, std::vector<double>{0.0, 0.4, 0.3}), Error);
}

TEST(SpeedLadder, MeshWallsAndTheirDisplayContinueTheirAngleAtEachStep) {
  testing::TempDir dir("ladder-mesh");
  const std::string mesh_case = small_mesh_drum_case(dir.path());
  const DrumSetup s = small_setup({"rotation.step_up_rpm=[120]", "rotation.ramp_up_s=0.05"}, mesh_case,
                                  (dir.path() / "m.toml").string());
  const std::vector<double> starts{0.0, 0.33};
  const mesh::MeshMotion& m0 = *s.scene.meshes[0].motion;
  const SceneSpec stage1 = stage_scene(s, starts);  // (holds the motion m1 refers to)
  const mesh::MeshMotion& m1 = *stage1.meshes[0].motion;
  EXPECT_EQ(mesh::rotation_angle(m1, 0.33), mesh::rotation_angle(m0, 0.33));
  EXPECT_NEAR(mesh::angular_speed(m1, 0.5), m0.omega * 120.0 / 50.0, 1e-12);
  const std::vector<mesh::MeshMotion> shown = stage_display_motions(s, starts);
  ASSERT_EQ(shown.size(), 1u);
  EXPECT_EQ(mesh::rotation_angle(shown[0], 0.61), mesh::rotation_angle(m1, 0.61));
  // the mesh clearance's sweep bound covers the faster stage
  EXPECT_NEAR(rotating_model(s, starts).meshes[0].max_wall_speed / rotating_model(s).meshes[0].max_wall_speed, 120.0 / 50.0, 1e-12);
}

// rotation.start_tilt_deg: the meshes that turn with the drum start at the tilt, so that a
// point of the bed turned by it sits where it sat on the mesh (the same overlap, the same
// facet); the drum's display turns likewise. A tilt of 90 deg or more is refused.
TEST(DrumSetup, StartTiltTurnsTheMeshesThatTurnWithTheDrum) {
  testing::TempDir dir("tilt-mesh");
  const std::string mesh_case = small_mesh_drum_case(dir.path());
  const DrumSetup s = small_setup({"rotation.start_tilt_deg=35"}, mesh_case, (dir.path() / "m.toml").string());
  const double tilt = 35.0 * pi / 180.0;
  EXPECT_DOUBLE_EQ(s.start_tilt, tilt);
  const mesh::MeshMotion& m = *s.scene.meshes[0].motion;
  const Vec3 x = s.center + Vec3{0.0107, 0.002, -0.004};  // near the side
  const Vec3 turned = s.center + rotate(x - s.center, s.axis, tilt);
  EXPECT_LT(norm(mesh::body_to_world(m, 0.0).apply_inverse(turned) - x), 1e-15);
  EXPECT_LT(norm(mesh::body_to_world(s.display_motions[0], 0.0).apply_inverse(turned) - x), 1e-15);
  // at 50 rpm the drum then turns on from the tilt
  EXPECT_NEAR(mesh::rotation_angle(m, 0.1), tilt + 2.0 * pi * 50.0 / 60.0 * 0.1, 1e-12);
  // the resting model (filling, settling) keeps the mesh where it was loaded
  EXPECT_EQ(mesh::rotation_angle(*resting_model(s).meshes[0].motion, 0.0), 0.0);
  // analytic walls: the display mesh turns with the tilt too
  const DrumSetup a = small_setup({"rotation.start_tilt_deg=35"});
  EXPECT_DOUBLE_EQ(mesh::rotation_angle(a.display_motions[0], 0.0), tilt);
  EXPECT_EQ(small_setup().start_tilt, 0.0);
  expect_input_error([] { small_setup({}, replace_line(30, "duration_s = 0.3\nstart_tilt_deg = 90")); }, "tiny.toml", 31,
                     "below 90 deg");
  expect_input_error([] { small_setup({}, replace_line(30, "duration_s = 0.3\nstart_tilt_deg = -5")); }, "tiny.toml", 31,
                     "start_tilt_deg");
}

// A drum written in millimetres but read as metres (scale 1000) cannot touch the bed.
TEST(DrumSetup, MeshOutsideTheDrumRefused) {
  testing::TempDir dir("far-mesh");
  mesh::DrumSpec d;
  d.diameter = 0.024;
  d.depth = 0.012;
  mesh::write_stl(dir.path() / "drum.stl", mesh::make_drum(d, false).shell, mesh::StlFormat::binary);
  const std::string mesh_case = replace_line(
      6, "depth_m = 0.012\nwalls = \"mesh\"\n[[drum.mesh]]\nfile = \"drum.stl\"\ntranslate_m = [1.0, 0.0, 0.0]\nrotates_with_drum = true");
  const std::string name = (dir.path() / "m.toml").string();
  expect_input_error([&] { small_setup({}, mesh_case, name); }, name, 8, "entirely outside the drum");
}

}  // namespace
}  // namespace grancal::drum

namespace grancal::drum {
namespace {

// Budgets (issue #16): a number that would make the run hang, or allocate without bound, is
// refused with its file:line before any work; --force (Limits::force) lets the absurd but
// possible ones through.
TEST(DrumSetupLimits, AOneRevolutionRunAtANanoRpmIsRefusedNotRun) {
  const std::string slow = replace_line(30, "revolutions = 1", replace_line(29, "speed_rpm = 1e-9"));
  expect_input_error([&] { small_setup({}, slow); }, "tiny.toml", 28, "timesteps");
}

TEST(DrumSetupLimits, AFemtosecondTimestepIsRefused) {
  expect_input_error([] { small_setup({}, replace_line(32, "dt_s = 1e-15")); }, "tiny.toml", 28, "more than the limit");
}

TEST(DrumSetupLimits, ForceLetsALongRunThrough) {
  const spec::CaseSpec c = spec::parse_case(replace_line(32, "dt_s = 1e-9"), "tiny.toml", {});
  EXPECT_THROW(make_setup(c), InputError);
  Limits forced;
  forced.force = true;
  EXPECT_NO_THROW(make_setup(c, forced));
}

TEST(DrumSetupLimits, ALargeDrumWithTinyParticlesIsRefusedWithTheMemoryFigure) {
  // a 24 m drum (metres typed for millimetres) of 1 mm spheres: ~3e8 particles, ~600 GB
  // (slow enough not to centrifuge; the timestep check's impact speed forced past)
  const std::string big = replace_line(
      32, "rayleigh_fraction = 0.2\nforce = true", replace_line(29, "speed_rpm = 5", replace_line(5, "inner_diameter_m = 24")));
  expect_input_error([&] { small_setup({}, big); }, "tiny.toml", 27, "GB of memory");
}

TEST(DrumSetupLimits, AFewParticlesInAHugeDrumDoNotEnumerateTheWholeLattice) {
  // 100 particles in a 20 m drum at 5 rpm: the whole fill lattice has ~4e8 sites (~20 GB),
  // the fill needs the 100 lowest of them
  const std::string sparse = replace_line(
      32, "rayleigh_fraction = 0.2\nforce = true",
      replace_line(29, "speed_rpm = 5", replace_line(27, "particle_count = 100", replace_line(5, "inner_diameter_m = 20"))));
  const DrumSetup s = small_setup({}, sparse);
  EXPECT_EQ(s.particle_count, 100);
}

TEST(DrumSetupLimits, TooManyVtkFramesAreRefused) {
  expect_input_error([] { small_setup({}, replace_line(38, "angle_interval_s = 0.01\nvtk_interval_s = 1e-9")); },
                     "tiny.toml", 36, "VTK frames");
}

}  // namespace
}  // namespace grancal::drum
