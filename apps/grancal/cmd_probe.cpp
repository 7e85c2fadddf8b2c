// grancal probe: what does this material pair do on impact? Computed by the engine itself.
#include <cstdio>
#include <fmt/format.h>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "grancal/probe/probe.hpp"

namespace grancal::cli {
namespace {

struct ProbeOptions {
  ProbeInput in;
  std::string rolling = "epsd2";
  bool json = false;
};

RollingModel parse_rolling(const std::string& s) {
  if (s == "none") return RollingModel::none;
  if (s == "cdt") return RollingModel::cdt;
  return RollingModel::epsd2;
}

nlohmann::json impact_json(const ImpactResult& r) {
  return {{"contact_time_s", r.contact_time}, {"peak_overlap_m", r.peak_overlap}, {"peak_force_n", r.peak_force},
          {"restitution", r.restitution}, {"probe_dt_s", r.dt}};
}

void print_probe(const ProbeReport& r, bool json) {
  const ProbeInput& in = r.input;
  if (json) {
    nlohmann::json j = {
        {"contact_time_s", r.wall.contact_time}, {"peak_overlap_m", r.wall.peak_overlap},
        {"peak_force_n", r.wall.peak_force}, {"restitution", r.wall.restitution},
        {"rayleigh_time_s", r.rayleigh_time}, {"recommended_dt_s", r.recommended_dt},
        {"hertz_contact_time_s", r.hertz_contact_time_wall}, {"hertz_peak_overlap_m", r.hertz_peak_overlap_wall},
        {"sphere_wall", impact_json(r.wall)}, {"sphere_sphere", impact_json(r.sphere)},
        {"input", {{"youngs_modulus_pa", in.particle.youngs_modulus}, {"poisson_ratio", in.particle.poisson_ratio},
                   {"density_kg_m3", in.particle.density}, {"radius_m", in.radius},
                   {"wall_youngs_modulus_pa", in.wall.youngs_modulus}, {"wall_poisson_ratio", in.wall.poisson_ratio},
                   {"restitution", in.pair.restitution}, {"mu", in.pair.mu}, {"mu_r", in.pair.mu_r},
                   {"impact_speed_m_s", in.impact_speed}, {"rolling_model", to_string(in.law.rolling)},
                   {"limit_force", in.law.limit_force}}}};
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("%s", fmt::format(
      "grancal probe: Y = {:.3g} Pa, nu = {}, rho = {} kg/m3, R = {:.4g} m; wall Y = {:.3g} Pa, nu = {}\n"
      "               e = {}, mu = {}, mu_r = {} ({}), impact speed {} m/s\n\n"
      "                          sphere-wall    sphere-sphere (head-on, equal)\n"
      "  contact time [s]        {:<14.4g} {:.4g}\n"
      "  peak overlap [m]        {:<14.4g} {:.4g}\n"
      "  peak normal force [N]   {:<14.4g} {:.4g}\n"
      "  restitution             {:<14.5f} {:.5f}\n\n"
      "  Hertz theory (wall, elastic): contact time {:.4g} s, peak overlap {:.4g} m\n"
      "  Rayleigh time {:.4g} s; recommended dt {:.3g} s (min of 20% t_R and t_c/50)\n",
      in.particle.youngs_modulus, in.particle.poisson_ratio, in.particle.density, in.radius, in.wall.youngs_modulus,
      in.wall.poisson_ratio, in.pair.restitution, in.pair.mu, in.pair.mu_r, to_string(in.law.rolling), in.impact_speed,
      r.wall.contact_time, r.sphere.contact_time, r.wall.peak_overlap, r.sphere.peak_overlap, r.wall.peak_force,
      r.sphere.peak_force, r.wall.restitution, r.sphere.restitution, r.hertz_contact_time_wall, r.hertz_peak_overlap_wall,
      r.rayleigh_time, r.recommended_dt).c_str());
}

}  // namespace

void add_probe_command(CLI::App& app) {
  auto opt = std::make_shared<ProbeOptions>();
  CLI::App* cmd = app.add_subcommand("probe", "Impact one sphere on a wall and on another sphere; report contact time, "
                                              "peak overlap and force, restitution, Rayleigh time and a timestep");
  ProbeInput& in = opt->in;
  cmd->add_option("--youngs", in.particle.youngs_modulus, "particle Young's modulus [Pa]")->capture_default_str();
  cmd->add_option("--poisson", in.particle.poisson_ratio, "particle Poisson ratio")->capture_default_str();
  cmd->add_option("--density", in.particle.density, "particle density [kg/m3]")->capture_default_str();
  cmd->add_option("--radius", in.radius, "particle radius [m]")->capture_default_str();
  cmd->add_option("--wall-youngs", in.wall.youngs_modulus, "wall Young's modulus [Pa]")->capture_default_str();
  cmd->add_option("--wall-poisson", in.wall.poisson_ratio, "wall Poisson ratio")->capture_default_str();
  cmd->add_option("--restitution,-e", in.pair.restitution, "coefficient of restitution")->capture_default_str();
  cmd->add_option("--mu", in.pair.mu, "sliding friction")->capture_default_str();
  cmd->add_option("--mu-r", in.pair.mu_r, "rolling friction")->capture_default_str();
  cmd->add_option("--speed", in.impact_speed, "impact speed [m/s]")->capture_default_str();
  cmd->add_option("--rolling", opt->rolling, "rolling model")->check(CLI::IsMember({"none", "cdt", "epsd2"}))->capture_default_str();
  cmd->add_flag("--limit-force", in.law.limit_force, "clamp the normal force at >= 0 (LIGGGHTS limitForce on)");
  cmd->add_flag("--json", opt->json, "print JSON");
  cmd->callback([opt] {
    opt->in.law.rolling = parse_rolling(opt->rolling);
    print_probe(run_probe(opt->in), opt->json);
  });
}

}  // namespace grancal::cli
