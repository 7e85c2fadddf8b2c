#include "grancal/drum/setup.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <unistd.h>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"
#include "grancal/drum/fill.hpp"
#include "grancal/drum/settling.hpp"
#include "grancal/drum/speed_ladder.hpp"
#include "grancal/mesh/drum_mesh.hpp"
#include "grancal/mesh/facet_kinks.hpp"
#include "grancal/mesh/mesh_query.hpp"
#include "grancal/mesh/motion.hpp"
#include "grancal/mesh/stl.hpp"

namespace grancal::drum {
namespace {

Vec3 axis_vector(spec::Axis a) {
  switch (a) {
    case spec::Axis::x: return {1.0, 0.0, 0.0};
    case spec::Axis::y: return {0.0, 1.0, 0.0};
    case spec::Axis::z: return {0.0, 0.0, 1.0};
  }
  return {0.0, 1.0, 0.0};
}

RollingModel rolling(spec::RollingModel m) {
  switch (m) {
    case spec::RollingModel::epsd2: return RollingModel::epsd2;
    case spec::RollingModel::cdt: return RollingModel::cdt;
    case spec::RollingModel::none: return RollingModel::none;
  }
  return RollingModel::epsd2;
}

int type_index(const DrumSetup& s, const std::string& name, const SourceLocation& where) {
  for (std::size_t k = 0; k < s.type_names.size(); ++k)
    if (s.type_names[k] == name) return static_cast<int>(k);
  throw InputError(where, "unknown material type '" + name + "'");
}

void add_materials(const spec::CaseSpec& c, DrumSetup& s) {
  for (const spec::MaterialType& t : c.materials.types) {
    Material m{t.name, t.density_kg_m3, t.youngs_modulus_pa, t.poisson_ratio, t.kind == spec::MaterialKind::wall};
    try {
      validate(m);
    } catch (const ParameterError& e) {
      throw InputError(t.where, e.what());
    }
    s.type_names.push_back(t.name);
    s.scene.materials.push_back(m);
  }
  for (const spec::PairSpec& p : c.materials.pairs) {
    const PairCoefficients coeff{p.restitution, p.mu, p.mu_r};
    try {
      validate(coeff, p.a + "-" + p.b);
    } catch (const ParameterError& e) {
      throw InputError(p.where, e.what());
    }
    s.scene.pairs.push_back({type_index(s, p.a, p.where), type_index(s, p.b, p.where), coeff});
  }
  s.scene.law.rolling = rolling(c.materials.rolling_model);
  s.scene.law.limit_force = c.materials.limit_force;
  s.scene.law.wall_rolling_relative = c.materials.wall_rolling_relative;
}

void add_classes(const spec::CaseSpec& c, DrumSetup& s) {
  double sum = 0.0;
  for (const spec::SizeClass& k : c.particles.classes) {
    ParticleClass pc;
    pc.type = type_index(s, k.type, k.where);
    pc.radius = k.radius_m;
    pc.density = s.scene.materials[pc.type].density;
    // by mass: n_i proportional to w_i / m_i
    pc.number_fraction = c.particles.basis == spec::FractionBasis::mass
                             ? k.fraction / (pc.density * pc.radius * pc.radius * pc.radius)
                             : k.fraction;
    sum += pc.number_fraction;
    s.classes.push_back(pc);
  }
  for (ParticleClass& pc : s.classes) pc.number_fraction /= sum;
}

// Particle count from the fill target (fill fraction or bulk volume via the solid fraction).
std::int64_t particle_count(const spec::CaseSpec& c, const DrumSetup& s) {
  double mean_volume = 0.0, mean_mass = 0.0;
  for (const ParticleClass& pc : s.classes) {
    const double v = 4.0 / 3.0 * pi * pc.radius * pc.radius * pc.radius;
    mean_volume += pc.number_fraction * v;
    mean_mass += pc.number_fraction * v * pc.density;
  }
  double n = 0.0;
  switch (c.fill.target) {
    case spec::FillTarget::particle_count: n = static_cast<double>(c.fill.particle_count); break;
    case spec::FillTarget::mass: n = c.fill.mass_kg / mean_mass; break;
    case spec::FillTarget::bulk_volume: n = c.fill.bulk_volume_m3 * c.fill.solid_fraction / mean_volume; break;
    case spec::FillTarget::fill_fraction:
      n = c.fill.fill_fraction * c.drum.volume_m3() * c.fill.solid_fraction / mean_volume;
      break;
  }
  if (!(n < 1e15))  // beyond any memory; llround would overflow
    throw InputError(c.fill.where_target, fmt::format("the fill target gives {:.3g} particles", n));
  const auto count = static_cast<std::int64_t>(std::llround(n));
  if (count < 1) throw InputError(c.fill.where_target, "the fill target gives no particle");
  return count;
}

// The motion of a wall that turns with the drum: from rest at t = 0 at the bed's start tilt
// (the bed is turned by it before the drum starts, drum/run.cpp), ramped to the speed.
mesh::MeshMotion turning_motion(const spec::CaseSpec& c, const DrumSetup& s) {
  mesh::MeshMotion m = mesh::rotation_rpm(s.center, s.axis, c.rotation.speed_rpm, s.ramp_time);
  m.start_angle = s.start_tilt;
  return m;
}

void add_analytic_walls(const spec::CaseSpec& c, DrumSetup& s) {
  const int wall = type_index(s, c.drum.wall_material, c.drum.where);
  const Spin turning{s.omega, s.ramp_time};
  // Front (-L/2) and back (+L/2) end walls as planes facing into the drum, then the side. The
  // front is the end snapshot.png looks from, and the end `grancal mesh drum --open-front`
  // leaves open for its plate (the thesis's Glass.stl). A plane spins about its own normal:
  // the front one faces +axis and turns with `turning`; the back one faces -axis, so it turns
  // with the drum at -omega about its normal.
  const Spin turning_back{-s.omega, s.ramp_time};
  PlaneWall back{s.center + s.axis * (0.5 * s.drum_depth), -s.axis, wall, c.drum.back_wall_rotates ? turning_back : Spin{}};
  PlaneWall front{s.center - s.axis * (0.5 * s.drum_depth), s.axis, wall, c.drum.front_wall_rotates ? turning : Spin{}};
  s.scene.planes = {back, front};
  CylinderWall side;
  side.center = s.center;
  side.axis = s.axis;
  side.radius = s.drum_radius;
  side.half_length = 0.5 * s.drum_depth;
  side.caps = false;  // the planes close it
  side.type = wall;
  side.spin = turning;
  s.scene.cylinders = {side};
  s.wall_names = {"back", "front", "side"};
  if (c.drum.back_wall_rotates) s.rotating_walls.push_back(0);
  if (c.drum.front_wall_rotates) s.rotating_walls.push_back(1);
  s.rotating_walls.push_back(2);
  mesh::DrumSpec look;
  look.diameter = 2.0 * s.drum_radius;
  look.depth = s.drum_depth;
  look.axis = c.drum.axis == spec::Axis::x ? mesh::Axis::x : (c.drum.axis == spec::Axis::y ? mesh::Axis::y : mesh::Axis::z);
  mesh::TriangleSoup soup = mesh::make_drum(look, false).shell;
  for (auto& tri : soup)
    for (Vec3& v : tri) v += s.center;
  s.display_meshes.push_back(mesh::TriangleMesh::from_soup(soup));
  s.display_motions.push_back(turning_motion(c, s));  // the side turns
}

void add_mesh_walls(const spec::CaseSpec& c, DrumSetup& s) {
  double r_max = 0.0;
  for (const ParticleClass& pc : s.classes) r_max = std::max(r_max, pc.radius);
  for (const spec::MeshSpec& m : c.drum.meshes) {
    if (!std::filesystem::exists(m.file)) throw InputError(m.where_file, "mesh file not found: " + m.file.string());
    // case file order: scale, rotate, translate  ==  p' = R (scale p + R^-1 t)
    mesh::LoadTransform load;
    load.scale = m.scale;
    load.rotation_axis = m.rotate_axis;
    load.rotation_angle = m.rotate_angle_deg * pi / 180.0;
    const Vec3 k = norm(m.rotate_axis) > 0.0 ? normalized(m.rotate_axis) : Vec3{0.0, 0.0, 1.0};
    load.translation = rotate(m.translate_m, k, -load.rotation_angle);
    mesh::TriangleMesh tri;
    try {
      tri = mesh::read_stl(m.file, load);
    } catch (const InputError&) {
      throw;
    } catch (const Error& e) {
      throw InputError(m.where_file, e.what());
    }
    if (tri.triangles().empty()) throw InputError(m.where_file, "mesh " + m.file.string() + " has no triangles");
    // a mesh that cannot touch the bed (entirely outside the drum's box) is a units or
    // transform mistake, e.g. millimetres read as metres
    const mesh::Aabb box = tri.bounding_box();
    const double reach = s.drum_radius + 0.5 * s.drum_depth;
    bool apart = false;
    for (int d = 0; d < 3; ++d)
      apart = apart || box.lo[d] > s.center[d] + reach || box.hi[d] < s.center[d] - reach;
    if (apart)
      throw InputError(m.where, fmt::format("mesh {} (bounding box [{:.4g}, {:.4g}, {:.4g}] .. [{:.4g}, {:.4g}, {:.4g}] m after "
                                            "its transform) lies entirely outside the drum; check its scale and translation",
                                            m.file.string(), box.lo.x, box.lo.y, box.lo.z, box.hi.x, box.hi.y, box.hi.z));
    s.display_meshes.push_back(tri);
    s.display_motions.push_back(m.rotates_with_drum ? turning_motion(c, s) : mesh::static_motion());
    MeshWall w;
    w.name = m.name;
    w.type = type_index(s, m.material, m.where);
    w.query = std::make_shared<const mesh::MeshQuery>(tri, 2.0 * r_max);
    w.motion = std::make_shared<const mesh::MeshMotion>(m.rotates_with_drum ? turning_motion(c, s) : mesh::static_motion());
    if (m.rotates_with_drum) {
      s.rotating_walls.push_back(static_cast<int>(s.scene.meshes.size()));
      const double kink = mesh::side_facet_kinks(tri, s.axis).median_deg;
      if (std::isfinite(kink) && (std::isnan(s.wall_facet_deg) || kink > s.wall_facet_deg)) s.wall_facet_deg = kink;
    }
    s.wall_names.push_back(m.name);
    s.scene.meshes.push_back(std::move(w));
  }
}

constexpr const char* force_hint = "; if you mean it, run with --force";

// Refuses absurd cases before any allocation or step (see Limits).
void check_budget(const spec::CaseSpec& c, const DrumSetup& s, const Limits& limits) {
  // the fill lattice (drum/fill.cpp, spacing 2.1 r_max) is enumerated a layer at a time
  double r_max = 0.0;
  for (const ParticleClass& pc : s.classes) r_max = std::max(r_max, pc.radius);
  const double a = 2.1 * r_max;
  const double layer_sites = (2.0 * s.drum_radius / a + 3.0) * (s.drum_depth / a + 3.0);
  const double lattice_sites = layer_sites * (2.0 * s.drum_radius / a + 3.0);
  const double have_d = static_cast<double>(machine_memory_bytes());
  if (!(layer_sites * 64.0 < 0.5 * have_d) || !(lattice_sites < 1e15))
    throw InputError(c.drum.where, fmt::format("the drum ({} m across, {} m deep) is {:.3g} particle diameters across: filling "
                                               "it would need about {:.3g} GB for one layer of the fill lattice (check the "
                                               "units of the drum and the radius)",
                                               2.0 * s.drum_radius, s.drum_depth, s.drum_radius / r_max,
                                               1e-9 * layer_sites * 64.0));
  const std::uint64_t need = estimated_run_bytes(s.particle_count), have = machine_memory_bytes();
  if (have > 0 && need > have / 10 * 9)
    throw InputError(c.fill.where_target,
                     fmt::format("the fill gives {} particles, which need about {:.3g} GB of memory; this machine has "
                                 "{:.3g} GB (larger particles or a smaller drum or fill?)",
                                 s.particle_count, 1e-9 * static_cast<double>(need), 1e-9 * static_cast<double>(have)));
  if (limits.force) return;
  if (s.particle_count > limits.max_particles)
    throw InputError(c.fill.where_target, fmt::format("the fill gives {} particles, more than the limit of {} (check the "
                                                      "radius and the drum's size and units){}",
                                                      s.particle_count, limits.max_particles, force_hint));
  const double dt = s.scene.dt;
  const double settle_steps = settle_steps_upper_bound(dt, c.settling.max_time_s, c.settling.stiffness_factor, s.level_to_target),
               rotate_steps = s.rotation_time / dt;
  if (!(settle_steps + rotate_steps <= limits.max_steps)) {
    const bool rotation = rotate_steps >= settle_steps;
    throw InputError(rotation ? c.rotation.where : c.settling.where,
                     fmt::format("the run would take {:.3g} timesteps ({:.3g} s of {} at dt = {:.3g} s), more than the "
                                 "limit of {:.3g} (check the speed, duration, revolutions and timestep){}",
                                 settle_steps + rotate_steps, rotation ? s.rotation_time : c.settling.max_time_s,
                                 rotation ? "rotation" : "settling", dt, limits.max_steps, force_hint));
  }
  const spec::OutputSpec& o = c.output;
  const auto count = [&](double interval) { return interval > 0.0 ? s.rotation_time / interval : 0.0; };
  if (count(o.vtk_interval_s) > limits.max_vtk_frames)
    throw InputError(o.where, fmt::format("output.vtk_interval_s = {} s writes {:.3g} VTK frames over {:.3g} s of rotation, "
                                          "more than the limit of {:.3g}{}",
                                          o.vtk_interval_s, count(o.vtk_interval_s), s.rotation_time, limits.max_vtk_frames,
                                          force_hint));
  for (const auto& [interval, key] : {std::pair{o.series_interval_s, "series_interval_s"}, {o.angle_interval_s, "angle_interval_s"}})
    if (count(interval) > limits.max_samples)
      throw InputError(o.where, fmt::format("output.{} = {} s takes {:.3g} samples over {:.3g} s of rotation, more than "
                                            "the limit of {:.3g}{}",
                                            key, interval, count(interval), s.rotation_time, limits.max_samples,
                                            force_hint));
}

}  // namespace

std::uint64_t estimated_run_bytes(std::int64_t particles) {
  return static_cast<std::uint64_t>(std::max<std::int64_t>(particles, 0)) * 2048u;
}

std::uint64_t machine_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  std::uint64_t bytes = pages > 0 && page > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) : 0;
  std::ifstream cg("/sys/fs/cgroup/memory.max");
  std::uint64_t limit = 0;
  if (cg >> limit && limit > 0 && (bytes == 0 || limit < bytes)) bytes = limit;  // "max" fails to parse: no limit
  return bytes;
}

DrumSetup make_setup(const spec::CaseSpec& c, const Limits& limits) {
  DrumSetup s;
  s.spec = c;
  s.center = c.drum.center_m;
  s.axis = axis_vector(c.drum.axis);
  s.gravity = c.gravity.acceleration_m_s2;
  s.drum_radius = c.drum.radius_m();
  s.drum_depth = c.drum.depth_m;
  s.omega = c.rotation.omega_rad_s();
  s.ramp_time = c.rotation.ramp_up_s;
  s.start_tilt = c.rotation.start_tilt_deg * pi / 180.0;
  s.stage_rpm = c.rotation.stage_rpm();
  for (std::size_t k = 0; k < s.stage_rpm.size(); ++k)
    s.stage_cap_s.push_back(k == 0 ? c.rotation.run_time_s() : c.rotation.stage_time_s(s.stage_rpm[k], s.stage_rpm[k - 1]));
  s.rotation_time = 0.0;
  for (double cap : s.stage_cap_s) s.rotation_time += cap;
  const double g_across = norm(s.gravity - s.axis * dot(s.gravity, s.axis));
  s.critical_rpm = 60.0 / (2.0 * pi) * std::sqrt(g_across / s.drum_radius);
  s.froude = s.omega * s.omega * s.drum_radius / g_across;
  if (c.rotation.speed_rpm > s.critical_rpm && !c.rotation.allow_supercritical)
    throw InputError(c.rotation.where_speed, fmt::format("{} rpm is above the critical (centrifuging) speed {:.1f} rpm of "
                                                         "this drum; set rotation.allow_supercritical = true to run it",
                                                         c.rotation.speed_rpm, s.critical_rpm));

  add_materials(c, s);
  add_classes(c, s);
  s.particle_count = particle_count(c, s);
  if (c.fill.target == spec::FillTarget::fill_fraction || c.fill.target == spec::FillTarget::bulk_volume) {
    s.level_to_target = true;
    s.target_fill_fraction =
        c.fill.target == spec::FillTarget::fill_fraction ? c.fill.fill_fraction : c.fill.bulk_volume_m3 / c.drum.volume_m3();
    s.particle_count = static_cast<std::int64_t>(std::ceil(DrumSetup::overfill_factor * static_cast<double>(s.particle_count)));
  }
  s.scene.gravity = s.gravity;

  double r_min = 1e300;
  std::vector<double> smallest(s.scene.materials.size(), 0.0);
  for (const ParticleClass& pc : s.classes) {
    r_min = std::min(r_min, pc.radius);
    double& sm = smallest[static_cast<std::size_t>(pc.type)];
    sm = sm == 0.0 ? pc.radius : std::min(sm, pc.radius);
  }
  s.scene.neighbor.skin = c.neighbor.skin_m > 0.0 ? c.neighbor.skin_m : 0.2 * r_min;
  s.scene.neighbor.sort_every = 1;

  if (c.drum.walls == spec::WallModel::analytic) add_analytic_walls(c, s);
  else add_mesh_walls(c, s);

  // timestep: explicit, or a fraction of the Rayleigh time; then the engine's checks, at the
  // impact speed of a fall across the drum plus the wall speed
  Model probe_model = compile_model(s.scene);
  probe_model.dt = 1.0;
  const double omega_top = s.stage_rpm.size() > 1 ? s.omega * s.stage_rpm.back() / s.stage_rpm.front() : s.omega;  // fastest stage
  const double impact = std::sqrt(2.0 * norm(s.gravity) * 2.0 * s.drum_radius) + omega_top * s.drum_radius;
  TimestepReport rep = assess_timestep(probe_model, smallest, impact);
  s.scene.dt = c.timestep.rule == spec::TimestepRule::explicit_dt ? c.timestep.dt_s : c.timestep.rayleigh_fraction * rep.rayleigh_time;
  rep.dt = s.scene.dt;
  s.timestep = rep;
  try {
    enforce_timestep(rep, c.timestep.force);
  } catch (const Error& e) {
    throw InputError(c.timestep.where, e.what());
  }
  compile_model(s.scene);  // validates the whole scene now, before any work
  check_budget(c, s, limits);
  check_fill_fits(s);
  return s;
}

Model resting_model(const DrumSetup& s, double softening) {
  if (!(softening > 0.0 && softening <= 1.0)) throw Error(fmt::format("resting_model: softening {} outside (0, 1]", softening));
  SceneSpec scene = s.scene;
  // Young's moduli times f: the Rayleigh time t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766)
  // (PHYSICS.md) grows as f^(-1/2), and the step with it, so dt / t_R (the case's stability
  // margin) is kept; the Hertz contact time grows as f^(-2/5), so a contact spans f^(1/10)
  // times as many steps (0.63x at f = 1/100)
  for (Material& m : scene.materials) m.youngs_modulus *= softening;
  scene.dt = s.scene.dt / std::sqrt(softening);
  for (PlaneWall& p : scene.planes) p.spin = {};
  for (CylinderWall& cyl : scene.cylinders) cyl.spin = {};
  for (MeshWall& m : scene.meshes) m.motion = std::make_shared<const mesh::MeshMotion>(mesh::static_motion());
  return compile_model(scene);
}

Model rotating_model(const DrumSetup& s) { return compile_model(s.scene); }

Model rotating_model(const DrumSetup& s, std::span<const double> stage_starts) {
  return compile_model(stage_scene(s, stage_starts));
}

double drive_torque(const DrumSetup& s, const std::vector<WallLoad>& loads) {
  double t = 0.0;
  const int first_mesh = static_cast<int>(s.scene.planes.size() + s.scene.cylinders.size());
  for (int w : s.rotating_walls) {
    const int index = s.scene.meshes.empty() ? w : first_mesh + w;
    // about the drum axis: each wall's torque is about its reference point, which lies on
    // the axis (a plane's point, a cylinder's centre), so its axial part is the torque about
    // the axis whichever way the wall faces
    if (index < static_cast<int>(loads.size())) t -= dot(loads[static_cast<std::size_t>(index)].torque, s.axis);
  }
  return t;
}

}  // namespace grancal::drum
