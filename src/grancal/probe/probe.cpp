#include "grancal/probe/probe.hpp"

#include <algorithm>
#include <cmath>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/model/pair_table.hpp"
#include "grancal/sim/step.hpp"

namespace grancal {
namespace {

SceneSpec probe_scene(const ProbeInput& in, bool with_wall, double dt) {
  SceneSpec spec;
  spec.materials = {in.particle, in.wall};
  spec.pairs.push_back({0, 0, in.pair});
  spec.pairs.push_back({0, 1, in.pair});
  spec.law = in.law;
  spec.gravity = {0.0, 0.0, 0.0};
  spec.dt = dt;
  spec.neighbor.skin = 0.2 * in.radius;
  if (with_wall) spec.planes.push_back(PlaneWall{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 1, {}});
  return spec;
}

void validate_input(const ProbeInput& in) {
  validate(in.particle);
  validate(in.wall);
  validate(in.pair, "probe");
  require_positive("radius", in.radius);
  require_positive("impact speed", in.impact_speed);
}

double sphere_mass(double density, double r) { return density * 4.0 / 3.0 * pi * r * r * r; }

// Integrates until the overlap has been positive and returns to zero (or a step cap).
template <typename Overlap, typename NormalForce>
void integrate_contact(const Model& model, State& s, double t_estimate, Overlap overlap, NormalForce normal_force,
                       ImpactResult& r) {
  bool in_contact = false;
  double t_start = 0.0;
  const auto cap = static_cast<std::int64_t>(50.0 * t_estimate / model.dt) + 1000;
  for (std::int64_t k = 0; k < cap; ++k) {
    step(model, s);
    const double d = overlap();
    if (d > 0.0) {
      if (!in_contact) { in_contact = true; t_start = s.time - model.dt; }
      r.peak_overlap = std::max(r.peak_overlap, d);
      r.peak_force = std::max(r.peak_force, normal_force());
    } else if (in_contact) {
      r.contact_time = s.time - t_start;
      return;
    }
  }
  throw Error("probe: the contact did not end (is the restitution too low to separate?)");
}

}  // namespace

ImpactResult probe_wall_impact(const ProbeInput& in) {
  validate_input(in);
  const PairConstants pc = make_pair_constants(in.particle, in.wall, in.pair);
  const double m = sphere_mass(in.particle.density, in.radius);
  const double t_est = hertz_contact_time(m, in.radius, pc.y_star, in.impact_speed);
  ImpactResult r;
  r.dt = t_est / in.steps_per_contact;
  const Model model = compile_model(probe_scene(in, true, r.dt));
  State s;
  s.particles.add(0, in.radius, in.particle.density, {0.0, 0.0, in.radius}, {0.0, 0.0, -in.impact_speed});
  auto& p = s.particles;
  integrate_contact(model, s, t_est, [&] { return p.radius[0] - p.x[0].z; },
                    [&] { return s.wall_loads.empty() ? 0.0 : -s.wall_loads[0].force.z; }, r);
  r.restitution = p.v[0].z / in.impact_speed;
  return r;
}

ImpactResult probe_sphere_impact(const ProbeInput& in, double radius_j, double density_j, double speed_i, double speed_j) {
  validate_input(in);
  require_positive("radius of the second sphere", radius_j);
  require_positive("density of the second sphere", density_j);
  Material mat_j = in.particle;
  mat_j.density = density_j;
  const PairConstants pc = make_pair_constants(in.particle, mat_j, in.pair);
  const double mi = sphere_mass(in.particle.density, in.radius), mj = sphere_mass(density_j, radius_j);
  const double m_star = mi * mj / (mi + mj), r_star = in.radius * radius_j / (in.radius + radius_j);
  const double u = speed_i + speed_j;
  const double t_est = hertz_contact_time(m_star, r_star, pc.y_star, u);
  ImpactResult r;
  r.dt = t_est / in.steps_per_contact;
  SceneSpec spec = probe_scene(in, false, r.dt);
  spec.materials.push_back(mat_j);
  spec.pairs.push_back({2, 2, in.pair});
  spec.pairs.push_back({0, 2, in.pair});
  spec.pairs.push_back({1, 2, in.pair});
  spec.neighbor.skin = 0.2 * std::min(in.radius, radius_j);
  const Model model = compile_model(spec);
  State s;
  s.particles.add(0, in.radius, in.particle.density, {-in.radius, 0.0, 0.0}, {speed_i, 0.0, 0.0});
  s.particles.add(2, radius_j, density_j, {radius_j, 0.0, 0.0}, {-speed_j, 0.0, 0.0});
  auto& p = s.particles;
  auto slot = [&](ParticleId pid) { return p.id[0] == pid ? 0 : 1; };  // arrays may be re-sorted
  const double p_before = mi * speed_i - mj * speed_j;
  integrate_contact(model, s, t_est,
                    [&] { return p.radius[0] + p.radius[1] - norm(p.x[0] - p.x[1]); },
                    [&] { return std::abs(p.f[static_cast<std::size_t>(slot(0))].x); }, r);
  const int a = slot(0), b = slot(1);
  r.restitution = (p.v[b].x - p.v[a].x) / u;
  const double p_after = p.mass[a] * p.v[a].x + p.mass[b] * p.v[b].x;
  r.momentum_error = std::abs(p_after - p_before) / (mi * speed_i + mj * speed_j);
  return r;
}

ProbeReport run_probe(const ProbeInput& in) {
  ProbeReport rep;
  rep.input = in;
  rep.wall = probe_wall_impact(in);
  rep.sphere = probe_sphere_impact(in, in.radius, in.particle.density, 0.5 * in.impact_speed, 0.5 * in.impact_speed);
  const PairConstants pc = make_pair_constants(in.particle, in.wall, in.pair);
  const double m = sphere_mass(in.particle.density, in.radius);
  rep.hertz_contact_time_wall = hertz_contact_time(m, in.radius, pc.y_star, in.impact_speed);
  rep.hertz_peak_overlap_wall =
      std::pow(15.0 * m * in.impact_speed * in.impact_speed / (16.0 * pc.y_star * std::sqrt(in.radius)), 0.4);
  rep.rayleigh_time = rayleigh_time(in.particle, in.radius);
  // the shortest contact of the two sets the limit
  const double t_c = std::min(rep.wall.contact_time, rep.sphere.contact_time);
  rep.recommended_dt = std::min(0.2 * rep.rayleigh_time, t_c / 50.0);
  return rep;
}

}  // namespace grancal
