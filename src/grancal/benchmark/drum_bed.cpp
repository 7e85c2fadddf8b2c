#include "grancal/benchmark/drum_bed.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <omp.h>
#include <utility>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/random.hpp"
#include "grancal/mesh/drum_mesh.hpp"
#include "grancal/mesh/mesh_query.hpp"
#include "grancal/mesh/motion.hpp"
#include "grancal/mesh/triangle_mesh.hpp"
#include "grancal/sim/step.hpp"

namespace grancal {

namespace {

// The drum (axis y through the origin, depth centred on 0) as a closed triangulated shell,
// binned at the particle diameter.
MeshWall drum_mesh_wall(double drum_r, double depth, double particle_r, const mesh::MeshMotion& motion) {
  mesh::DrumSpec ds;
  ds.diameter = 2.0 * drum_r;
  ds.depth = depth;
  ds.axis = mesh::Axis::y;
  const mesh::DrumMeshes meshes = mesh::make_drum(ds, false);
  auto query = std::make_shared<const mesh::MeshQuery>(mesh::TriangleMesh::from_soup(meshes.shell), 2.0 * particle_r);
  return MeshWall{"drum", std::move(query), std::make_shared<const mesh::MeshMotion>(motion), 1};
}

}  // namespace

DrumBed make_drum_bed(const DrumBedOptions& opt) {
  if (opt.particles < 1) throw ParameterError("particles", opt.particles, "at least 1");
  const double r = opt.radius;
  // Bulk volume N (4/3 pi r^3) / 0.6 = fill * drum volume, drum volume = pi R^2 L with L = R.
  const double bulk = opt.particles * 4.0 / 3.0 * pi * r * r * r / 0.6;
  const double drum_r = std::cbrt(bulk / (opt.fill * pi));
  DrumBed bed;
  bed.drum_radius = drum_r;
  bed.drum_depth = drum_r;

  SceneSpec spec;
  spec.materials = {Material{"sugar", 1570.0, 4.5e8, 0.252, false}, Material{"wall", 0.0, 4.5e8, 0.252, true}};
  spec.pairs = {{0, 0, {0.16, 0.5, 1.0}}, {0, 1, {0.16, 0.5, 1.0}}};
  spec.law.rolling = RollingModel::epsd2;
  spec.gravity = {0.0, 0.0, -standard_gravity};
  spec.dt = opt.dt;
  spec.neighbor.skin = opt.skin_over_radius * r;
  CylinderWall drum;
  drum.center = {0.0, 0.0, 0.0};
  drum.axis = {0.0, 1.0, 0.0};
  drum.radius = drum_r;
  drum.half_length = 0.5 * bed.drum_depth;
  drum.type = 1;
  drum.spin.omega = 0.0;
  if (opt.mesh_walls) spec.meshes.push_back(drum_mesh_wall(drum_r, bed.drum_depth, r, mesh::static_motion()));
  else spec.cylinders.push_back(drum);
  bed.model = compile_model(spec);

  // Lattice sites inside the drum (clear of the walls), lowest first.
  struct Site { double z; Vec3 p; };
  std::vector<Site> sites;
  const double a = 2.1 * r;
  const int nr = static_cast<int>(drum_r / a) + 1, ny = static_cast<int>(bed.drum_depth / a) + 1;
  const double side = opt.mesh_walls ? drum_r * std::cos(pi / mesh::default_drum_segments()) : drum_r;
  for (int iz = -nr; iz <= nr; ++iz)
    for (int ix = -nr; ix <= nr; ++ix)
      for (int iy = -ny; iy <= ny; ++iy) {
        const Vec3 p{ix * a, iy * a, iz * a};
        if (std::hypot(p.x, p.z) > side - 1.01 * r || std::abs(p.y) > drum.half_length - 1.01 * r) continue;
        sites.push_back({p.z, p});
      }
  if (static_cast<int>(sites.size()) < opt.particles) throw Error("drum bed: the lattice does not hold the particles");
  std::stable_sort(sites.begin(), sites.end(), [](const Site& s1, const Site& s2) { return s1.z < s2.z; });
  Random rng(opt.seed);
  bed.state.particles.reserve(opt.particles);
  for (int k = 0; k < opt.particles; ++k) {
    const Vec3 jitter{rng.uniform(-0.025, 0.025) * r, rng.uniform(-0.025, 0.025) * r, rng.uniform(-0.025, 0.025) * r};
    bed.state.particles.add(0, r, 1570.0, sites[static_cast<std::size_t>(k)].p + jitter);
  }
  bed.state.particles_changed();
  // Settle with softened spheres, stiffening by 2x per stage up to the real modulus. The
  // Rayleigh time scales as Y^(-1/2), so a softer stage takes a proportionally larger dt.
  for (double factor = 0.01; factor < 1.0; factor *= 2.0) {
    SceneSpec soft = spec;
    for (Material& m : soft.materials) m.youngs_modulus *= factor;
    soft.dt = spec.dt / std::sqrt(factor);
    soft.neighbor.skin = 0.3 * r;
    const Model soft_model = compile_model(soft);
    bed.state.forces_valid = false;
    bed.state.neighbor.dirty = true;
    run_steps(soft_model, bed.state, factor == 0.01 ? opt.soft_settle_steps : opt.soft_settle_steps / 16);
  }
  bed.state.forces_valid = false;
  bed.state.neighbor.dirty = true;  // the real skin
  run_steps(bed.model, bed.state, opt.settle_steps);
  // start turning: the model is immutable, so make the spinning one
  if (opt.mesh_walls) {
    bed.state.time = 0.0;  // the mesh turns by omega t from its settled pose
    spec.meshes[0].motion = std::make_shared<const mesh::MeshMotion>(mesh::rotation_rpm({}, drum.axis, opt.rpm));
  } else {
    spec.cylinders[0].spin.omega = 2.0 * pi * opt.rpm / 60.0;
  }
  bed.model = compile_model(spec);
  return bed;
}

BenchResult time_steps(DrumBed& bed, int threads, std::int64_t steps, std::int64_t warmup) {
  omp_set_num_threads(threads);
  run_steps(bed.model, bed.state, warmup);
  const std::int64_t builds0 = bed.state.neighbor.builds;
  const auto t0 = std::chrono::steady_clock::now();
  run_steps(bed.model, bed.state, steps);
  const auto t1 = std::chrono::steady_clock::now();
  BenchResult r;
  r.particles = bed.state.particles.size();
  r.threads = threads;
  r.steps = steps;
  r.wall_s = std::chrono::duration<double>(t1 - t0).count();
  r.particle_steps_per_s = static_cast<double>(r.particles) * static_cast<double>(steps) / r.wall_s;
  r.contacts_per_particle = static_cast<double>(bed.state.contact_count()) / r.particles;
  r.neighbor_builds = bed.state.neighbor.builds - builds0;
  return r;
}

}  // namespace grancal
