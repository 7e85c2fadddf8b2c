// [case], [rotation], [timestep], [settling], [neighbor], [gravity], [output], [early_stop]:
// how the experiment runs and what it records.
#include <cmath>
#include <fmt/format.h>

#include "grancal/core/constants.hpp"
#include "grancal/spec/parse_sections.hpp"

namespace grancal::spec::detail {

CaseInfo read_info(TableReader& root, const std::string& default_name) {
  TableReader t = root.optional_table("case");
  CaseInfo info;
  info.name = t.optional_string("name").value_or(default_name);
  info.description = t.optional_string("description").value_or("");
  info.seed = static_cast<std::uint64_t>(t.optional_integer("seed", 0).value_or(1));
  t.finish();
  return info;
}

RotationSpec read_rotation(TableReader& root) {
  TableReader t = root.table("rotation");
  RotationSpec r;
  r.where = t.where();
  r.where_speed = t.where("speed_rpm");
  r.speed_rpm = t.number("speed_rpm", positive);
  r.ramp_up_s = t.number_or("ramp_up_s", 0.0, non_negative);
  r.where_step_up = t.where("step_up_rpm");
  if (t.has("step_up_rpm")) {
    r.step_up_rpm = t.number_list("step_up_rpm", positive);
    double below = r.speed_rpm;
    for (double rpm : r.step_up_rpm) {
      if (!(rpm > below))
        t.fail("step_up_rpm", fmt::format("the ladder's speeds must rise: {} rpm follows {} rpm (rotation.speed_rpm is "
                                          "the first stage)", rpm, below));
      below = rpm;
    }
  }
  r.length = static_cast<RunLength>(t.exactly_one_of({"revolutions", "duration_s"}));
  if (r.length == RunLength::revolutions) {
    r.revolutions = t.number("revolutions", positive);
  } else {
    r.duration_s = t.number("duration_s", positive);
  }
  r.allow_supercritical = t.boolean_or("allow_supercritical", false);
  r.start_tilt_deg = t.number_or("start_tilt_deg", 0.0, non_negative);
  if (!(r.start_tilt_deg < 90.0))
    t.fail("start_tilt_deg", fmt::format("{} deg: the bed's start tilt must be below 90 deg (a number of degrees, e.g. 35, "
                                         "a little below the expected angle of repose)", r.start_tilt_deg));
  t.finish();
  return r;
}

TimestepSpec read_timestep(TableReader& root) {
  TableReader t = root.table("timestep");
  TimestepSpec s;
  s.where = t.where();
  s.rule = static_cast<TimestepRule>(t.exactly_one_of({"dt_s", "rayleigh_fraction"}));
  if (s.rule == TimestepRule::explicit_dt) {
    s.dt_s = t.number("dt_s", positive);
    s.where = t.where("dt_s");
  } else {
    s.rayleigh_fraction = t.number("rayleigh_fraction", positive);
    s.where = t.where("rayleigh_fraction");
  }
  s.force = t.boolean_or("force", false);
  t.finish();
  return s;
}

SettlingSpec read_settling(TableReader& root) {
  TableReader t = root.table("settling");
  SettlingSpec s;
  s.where = t.where();
  s.ke_per_particle_j = t.number("ke_per_particle_j", positive);
  s.max_time_s = t.number_or("max_time_s", s.max_time_s, positive);
  s.stiffness_factor = t.number_or("stiffness_factor", s.stiffness_factor, unit_open_closed);
  t.finish();
  return s;
}

NeighborSpec read_neighbor(TableReader& root, const ParticlesSpec& particles) {
  TableReader t = root.optional_table("neighbor");
  NeighborSpec n;
  n.where = t.present() ? t.where("skin_m") : t.where();
  n.skin_m = t.number_or("skin_m", particles.min_radius_m(), positive);
  t.finish();
  return n;
}

GravitySpec read_gravity(TableReader& root, const DrumSpec& drum) {
  TableReader t = root.optional_table("gravity");
  GravitySpec g;
  g.where = t.present() ? t.where("acceleration_m_s2") : t.where();
  g.acceleration_m_s2 = t.vec3_or("acceleration_m_s2", g.acceleration_m_s2);
  // The part of g across the drum axis drives the flow; without it there is no drum flow.
  Vec3 across = g.acceleration_m_s2;
  across[static_cast<int>(drum.axis)] = 0.0;
  if (!(norm(across) > 1e-9 * norm(g.acceleration_m_s2)) || norm(across) == 0.0) {
    t.fail("acceleration_m_s2", fmt::format("gravity must have a component across the drum axis ({})",
                                            to_string(drum.axis)));
  }
  t.finish();
  return g;
}

OutputSpec read_output(TableReader& root) {
  TableReader t = root.optional_table("output");
  OutputSpec o;
  o.where = t.where();
  o.vtk_interval_s = t.number_or("vtk_interval_s", o.vtk_interval_s, non_negative);
  o.series_interval_s = t.number_or("series_interval_s", o.series_interval_s, non_negative);
  o.angle_interval_s = t.number_or("angle_interval_s", o.angle_interval_s, positive);
  o.images = t.boolean_or("images", o.images);
  o.vtk_ascii = t.choice_or("vtk_format", {"binary", "ascii"}, 0) == 1;
  t.finish();
  return o;
}

EarlyStopSpec read_early_stop(TableReader& root) {
  TableReader t = root.optional_table("early_stop");
  EarlyStopSpec e;
  e.where = t.where();
  if (!t.present()) {
    t.declare({"standard_error_deg", "min_rotation_s", "min_after_step_s", "min_cycles"});  // valid keys for --set
    return e;
  }
  e.enabled = true;
  e.standard_error_deg = t.number("standard_error_deg", positive);
  e.min_rotation_s = t.number_or("min_rotation_s", 0.0, non_negative);
  e.min_after_step_s = t.optional_number("min_after_step_s", non_negative);
  e.min_cycles = t.optional_integer("min_cycles", 2).value_or(e.min_cycles);
  t.finish();
  return e;
}

// Critical (centrifuging) speed w_c = sqrt(g / R_drum) (thesis equation 31, PHYSICS.md).
void check_speed(const CaseSpec& spec) {
  const double g = norm(spec.gravity.acceleration_m_s2);
  const double omega_c = std::sqrt(g / spec.drum.radius_m());
  const double rpm_c = omega_c * 60.0 / (2.0 * pi);
  if (spec.rotation.omega_rad_s() > omega_c && !spec.rotation.allow_supercritical) {
    throw InputError(spec.rotation.where_speed,
                     fmt::format("{} rpm is above this drum's critical speed {:.4g} rpm (w_c = sqrt(g/R)); set "
                                 "rotation.allow_supercritical = true to run it anyway",
                                 spec.rotation.speed_rpm, rpm_c));
  }
  for (double rpm : spec.rotation.step_up_rpm)
    if (rpm > rpm_c && !spec.rotation.allow_supercritical)
      throw InputError(spec.rotation.where_step_up,
                       fmt::format("the ladder's {} rpm is above this drum's critical speed {:.4g} rpm (w_c = sqrt(g/R)); set "
                                   "rotation.allow_supercritical = true to run it anyway",
                                   rpm, rpm_c));
}

}  // namespace grancal::spec::detail
