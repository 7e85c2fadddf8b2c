// Beds in a triangulated drum (mesh::make_drum, 72 segments, closed ends) against the same
// drum as the analytic closed cylinder (CylinderWall). Checks: a bed turned at 50 rpm for
// 3 revolutions stays inside and its kinetic energy stays bounded; the mesh drum and the
// cylinder give the same time-averaged bed centre of mass (2% of the drum radius) and the
// same drive torque; a bed at rest is carried by the mesh (its weight, 0.5%).
//
// Sizes: soft 5 mm spheres (Y = 1e6 Pa) in a drum 4 diameters deep, so that the whole file
// runs in a few tens of seconds on 2 cores. The full-size sugar drum belongs in validation/.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "grancal/core/random.hpp"
#include "grancal/mesh/drum_mesh.hpp"
#include "grancal/mesh/mesh_query.hpp"
#include "grancal/mesh/motion.hpp"
#include "grancal/mesh/triangle_mesh.hpp"
#include "grancal/sim/step.hpp"
#include "scenes.hpp"

using namespace grancal;
using namespace grancal::verification;

namespace {

constexpr double r_min = 4.5e-3, r_max = 5.5e-3;
constexpr double depth = 40e-3;  // drum depth: four mean diameters
constexpr double fill = 0.3;     // bulk volume / drum volume (bulk solid fraction 0.6)
constexpr double rpm = 50.0;
constexpr double ramp = 0.1;     // [s] spin-up of the drum
constexpr double impact_speed = 2.0;  // [m/s] the timestep's speed scale: ~sqrt(2 g R) + omega R

Material bead() { return {"bead", 2500.0, 1.0e6, 0.25, false}; }
Material drum_wall() { return {"drum", 0.0, 1.0e6, 0.25, true}; }

enum class Walls { mesh, analytic };

struct Drum {
  Model model;
  State state;
  double radius = 0.0;  // of the circle through the mesh's corners, = the cylinder's radius
  double omega = 0.0;   // full angular speed about +y [rad/s]
};

// Drum radius holding n spheres of mean radius 5 mm at the fill: n (4/3) pi r^3 / 0.6 = fill pi R^2 L.
double drum_radius_for(int n) {
  const double r = 0.5 * (r_min + r_max);
  return std::sqrt(n * 4.0 / 3.0 * pi * r * r * r / 0.6 / (fill * pi * depth));
}

SceneSpec drum_spec(Walls walls, double radius, double turn_rpm) {
  SceneSpec spec = one_type_scene(bead(), drum_wall(), {0.5, 0.5, 0.1}, RollingModel::epsd2,
                                  {0.0, 0.0, -standard_gravity}, 0.2 * r_min);
  if (walls == Walls::mesh) {
    mesh::DrumSpec ds;
    ds.diameter = 2.0 * radius;
    ds.depth = depth;
    ds.axis = mesh::Axis::y;
    const mesh::DrumMeshes meshes = mesh::make_drum(ds, false);
    auto query = std::make_shared<const mesh::MeshQuery>(mesh::TriangleMesh::from_soup(meshes.shell), 2.0 * r_max);
    auto motion = std::make_shared<const mesh::MeshMotion>(mesh::rotation_rpm({}, {0.0, 1.0, 0.0}, turn_rpm, ramp));
    spec.meshes.push_back(MeshWall{"drum", query, motion, 1});
  } else {
    CylinderWall c;
    c.center = {};
    c.axis = {0.0, 1.0, 0.0};
    c.radius = radius;
    c.half_length = 0.5 * depth;
    c.type = 1;
    c.spin = {2.0 * pi * turn_rpm / 60.0, ramp};
    spec.cylinders.push_back(c);
  }
  return spec;
}

// dt = min(0.2 t_R, t_c / 12) at the impact speed (PHYSICS.md "Timestep"): 12 steps per
// Hertz impact rather than the engine's recommended 50, which keeps these beds affordable and
// stays inside the engine's rule (t_c / dt >= 10, dt <= t_R), enforced here. Velocity Verlet
// is stable far beyond that (omega dt = pi / 12 per contact half-period).
Model compile_drum(SceneSpec spec) {
  spec.dt = 1.0;
  const TimestepReport probe = assess_timestep(compile_model(spec), {r_min, 0.0}, impact_speed);
  spec.dt = std::min(0.2 * probe.rayleigh_time, probe.contact_time / 12.0);
  Model m = compile_model(spec);
  enforce_timestep(assess_timestep(m, {r_min, 0.0}, impact_speed), false);
  return m;
}

// n spheres (radii uniform in [r_min, r_max], seeded) on a cubic lattice of spacing
// 2.2 r_max, the lowest sites inside the drum first, at rest; the drum spins up from t = 0.
Drum make_drum(Walls walls, int n, double turn_rpm) {
  Drum d;
  d.radius = drum_radius_for(n);
  d.omega = 2.0 * pi * turn_rpm / 60.0;
  d.model = compile_drum(drum_spec(walls, d.radius, turn_rpm));
  std::vector<Vec3> sites;
  const double a = 2.2 * r_max, reach = d.radius * std::cos(pi / 72.0) - 1.05 * r_max;
  const int nr = static_cast<int>(d.radius / a) + 1;
  for (int iz = -nr; iz <= nr; ++iz)
    for (int ix = -nr; ix <= nr; ++ix)
      for (double y = -0.5 * depth + 1.05 * r_max; y <= 0.5 * depth - 1.05 * r_max; y += a) {
        const Vec3 p{ix * a, y, iz * a};
        if (std::hypot(p.x, p.z) < reach) sites.push_back(p);
      }
  std::stable_sort(sites.begin(), sites.end(), [](const Vec3& p, const Vec3& q) { return p.z < q.z; });
  if (static_cast<int>(sites.size()) < n) throw std::logic_error("drum lattice too small");
  Random rng(2022);
  for (int k = 0; k < n; ++k) d.state.particles.add(0, rng.uniform(r_min, r_max), bead().density, sites[static_cast<std::size_t>(k)]);
  return d;
}

double total_mass(const ParticleStore& p) {
  double m = 0.0;
  for (double mi : p.mass) m += mi;
  return m;
}

Vec3 centre_of_mass(const ParticleStore& p) {
  Vec3 c{};
  for (int i = 0; i < p.size(); ++i) c += p.x[i] * p.mass[i];
  return c / total_mass(p);
}

// Particles whose centre is outside the drum (beyond the circle through the mesh corners or
// the end discs): escaped through the wall.
int escaped(const Drum& d) {
  const ParticleStore& p = d.state.particles;
  int out = 0;
  for (int i = 0; i < p.size(); ++i)
    if (std::hypot(p.x[i].x, p.x[i].z) > d.radius || std::abs(p.x[i].y) > 0.5 * depth) ++out;
  return out;
}

// Time averages over a run segment: centre of mass, the drum's axial torque (load on the
// wall, sim/state.hpp WallLoad::axial_torque) and the gravity torque on the bed about the
// axis, (x_com x M g) . y.
struct Averages {
  Vec3 com;
  double wall_torque = 0.0;
  double gravity_torque = 0.0;
};

Averages average_over(Drum& d, double duration, int sample_every) {
  const int steps = static_cast<int>(duration / d.model.dt);
  const Vec3 axis{0.0, 1.0, 0.0};
  Averages avg;
  int samples = 0;
  const double mass = total_mass(d.state.particles);
  for (int k = 0; k < steps; ++k) {
    step(d.model, d.state);
    if (k % sample_every != 0) continue;
    const Vec3 com = centre_of_mass(d.state.particles);
    avg.com += com;
    avg.wall_torque += d.state.wall_loads.at(0).axial_torque;
    avg.gravity_torque += dot(cross(com, d.model.gravity * mass), axis);
    ++samples;
  }
  avg.com = avg.com / samples;
  avg.wall_torque /= samples;
  avg.gravity_torque /= samples;
  return avg;
}

}  // namespace

// 2000 spheres, 50 rpm (drum radius 0.21 m, Froude number omega^2 R / g = 0.6), 3 revolutions
// (3.6 s), sampled every 200 steps: no centre ever leaves
// the drum, and the bed's kinetic energy stays below the bound M (2 g R + (omega R)^2 / 2)
// (every particle falling the drum's diameter and moving with the wall), while the drum
// visibly drags the bed (mean kinetic energy above 10% of the rigid rotation's,
// (1/2) omega^2 sum m r_perp^2).
// One thread: the run is reproducible, and on a loaded 2-core machine the engine's fork/join
// per step costs more than it gains at this size.
TEST(MeshDrum, BedTurnedThreeRevolutionsStaysInsideWithBoundedEnergy) {
  const ScopedThreads one_thread(1);
  Drum d = make_drum(Walls::mesh, 2000, rpm);
  const double revolution = 60.0 / rpm;
  const int steps = static_cast<int>(3.0 * revolution / d.model.dt);
  const double mass = total_mass(d.state.particles);
  const double bound = mass * (2.0 * standard_gravity * d.radius + 0.5 * d.omega * d.omega * d.radius * d.radius);
  double worst_ke = 0.0, ke_last_revolution = 0.0, rigid_last_revolution = 0.0;
  int worst_escaped = 0;
  for (int k = 0; k < steps; ++k) {
    step(d.model, d.state);
    if (k % 200 != 0) continue;
    const double ke = translational_energy(d.state.particles) + rotational_energy(d.state.particles);
    worst_ke = std::max(worst_ke, ke);
    worst_escaped = std::max(worst_escaped, escaped(d));
    if (d.state.time > 2.0 * revolution) {
      ke_last_revolution += ke;
      const ParticleStore& p = d.state.particles;
      for (int i = 0; i < p.size(); ++i)
        rigid_last_revolution += 0.5 * d.omega * d.omega * p.mass[i] * (p.x[i].x * p.x[i].x + p.x[i].z * p.x[i].z);
    }
  }
  EXPECT_EQ(worst_escaped, 0);
  EXPECT_EQ(escaped(d), 0);
  EXPECT_LT(worst_ke, bound);
  EXPECT_GT(ke_last_revolution, 0.1 * rigid_last_revolution) << "the turning drum should carry the bed";
  EXPECT_EQ(d.state.mesh_contact_overflow, 0);
}

namespace {

// The same 300-sphere bed in the mesh drum and in the cylinder, 50 rpm: half a revolution to
// spin up and reach the steady state, then averaged over 1.5 revolutions (computed once for
// the tests below).
struct DrumPair {
  double radius = 0.0, omega = 0.0;
  Averages mesh, analytic;
};

const DrumPair& turned_pair() {
  static const DrumPair pair = [] {
    DrumPair out;
    const double revolution = 60.0 / rpm;
    for (Walls w : {Walls::mesh, Walls::analytic}) {
      Drum d = make_drum(w, 300, rpm);
      run_steps(d.model, d.state, static_cast<std::int64_t>(0.5 * revolution / d.model.dt));
      (w == Walls::mesh ? out.mesh : out.analytic) = average_over(d, 1.5 * revolution, 10);
      out.radius = d.radius;
      out.omega = d.omega;
    }
    return out;
  }();
  return pair;
}

}  // namespace

// Time-averaged centre of mass: the polygonal drum (inscribed radius R cos(pi/72), 0.1%
// smaller) and the cylinder agree within 2% of R. Both beds are lifted in the turning
// direction: turning by +omega about +y carries the bottom of the drum towards -x, so the
// centre of mass lies at x < 0.
TEST(MeshDrum, SameTimeAveragedCentreOfMassAsTheCylinder) {
  const DrumPair& p = turned_pair();
  EXPECT_LT(norm(p.mesh.com - p.analytic.com), 0.02 * p.radius)
      << "mesh (" << p.mesh.com.x << ", " << p.mesh.com.z << ") vs cylinder (" << p.analytic.com.x << ", "
      << p.analytic.com.z << ")";
  for (const Averages* a : {&p.mesh, &p.analytic}) {
    EXPECT_LT(a->com.z, -0.3 * p.radius) << "the bed lies in the lower part of the drum";
    EXPECT_LT(a->com.x, -0.05 * p.radius) << "the bed is lifted in the turning direction";
  }
}

// Drive torque. In steady rotation the bed's angular momentum about the axis is constant on
// average, so the walls' torque on the bed balances gravity's: the load on the drum about
// its axis (what the bed exerts on the wall) equals (x_com x M g) . axis on average (5%).
// The bed is dragged up in the turning direction, so it pulls the drum back: the axial load
// torque opposes omega (sign). The mesh and the cylinder agree within 10%.
TEST(MeshDrum, DriveTorqueMatchesGravityTorqueAndTheCylinder) {
  const DrumPair& p = turned_pair();
  for (const Averages* a : {&p.mesh, &p.analytic}) {
    EXPECT_LT(a->wall_torque * p.omega, 0.0) << "the bed resists the drive";
    EXPECT_NEAR(a->wall_torque, a->gravity_torque, 0.05 * std::abs(a->gravity_torque));
  }
  EXPECT_NEAR(p.mesh.wall_torque, p.analytic.wall_torque, 0.10 * std::abs(p.analytic.wall_torque));
}

// A bed settled in the mesh drum at rest: the sum of the loads on the walls is M g - sum(m a)
// exactly (pair forces cancel), and at rest the mesh carries the weight (0.5%).
TEST(MeshDrum, RestingBedWeightIsCarriedByTheMesh) {
  Drum d = make_drum(Walls::mesh, 300, 0.0);
  run_steps(d.model, d.state, static_cast<std::int64_t>(1.5 / d.model.dt));
  const ParticleStore& p = d.state.particles;
  ASSERT_EQ(d.state.wall_loads.size(), 1u);
  const Vec3 load = d.state.wall_loads[0].force;
  Vec3 net{};
  for (int i = 0; i < p.size(); ++i) net += p.f[i];
  const Vec3 weight = d.model.gravity * total_mass(p);
  EXPECT_LT(norm(load + net - weight), 1e-9 * norm(weight)) << "momentum balance of the loads";
  EXPECT_NEAR(load.z, weight.z, 0.005 * norm(weight));
  EXPECT_NEAR(load.x, 0.0, 0.005 * norm(weight));
  EXPECT_NEAR(load.y, 0.0, 0.005 * norm(weight));
  // at rest the bed's centre of mass is on the vertical through the axis, so no axial torque
  // beyond the bed's residual asymmetry: |T| < 2% of M g R
  EXPECT_LT(std::abs(d.state.wall_loads[0].axial_torque), 0.02 * norm(weight) * d.radius);
}
