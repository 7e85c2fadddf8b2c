// to_toml: the effective case written back as TOML, every key explicit, so that
// parse_case(to_toml(c)) == c (numbers in shortest round-trip form).
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <sstream>

#include "grancal/spec/case.hpp"

namespace grancal::spec {

namespace {

// Shortest text that reads back as exactly v; scientific for very large or small magnitudes
// (5.5e+10 rather than 55000000000.0).
std::string number(double v) {
  const double magnitude = std::abs(v);
  const bool scientific = magnitude >= 1e5 || (magnitude > 0.0 && magnitude < 1e-3);
  char buffer[64];
  const auto result = scientific ? std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::scientific)
                                 : std::to_chars(buffer, buffer + sizeof buffer, v);
  std::string s(buffer, result.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // keep it a TOML float
  return s;
}

std::string toml_string(std::string_view text) {
  std::string s = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') {
      s += '\\';
      s += c;
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      s += fmt::format("\\u{:04X}", static_cast<unsigned>(static_cast<unsigned char>(c)));
    } else {
      s += c;
    }
  }
  return s + "\"";
}

std::string boolean(bool b) { return b ? "true" : "false"; }
std::string vec3(const Vec3& v) { return fmt::format("[{}, {}, {}]", number(v.x), number(v.y), number(v.z)); }

std::string list(const std::vector<double>& values) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + number(values[i]);
  return s + "]";
}

class Writer {
 public:
  void table(std::string_view header) { out_ << "\n[" << header << "]\n"; }
  void table_entry(std::string_view header) { out_ << "\n[[" << header << "]]\n"; }
  void key(std::string_view k, const std::string& value) { out_ << k << " = " << value << "\n"; }
  std::string str() const { return out_.str(); }
  std::ostringstream& stream() { return out_; }

 private:
  std::ostringstream out_;
};

void write_info(Writer& w, const CaseInfo& info) {
  w.table("case");
  w.key("name", toml_string(info.name));
  w.key("description", toml_string(info.description));
  w.key("seed", fmt::format("{}", info.seed));
}

void write_drum(Writer& w, const DrumSpec& d) {
  w.table("drum");
  w.key("inner_diameter_m", number(d.inner_diameter_m));
  w.key("depth_m", number(d.depth_m));
  w.key("axis", toml_string(to_string(d.axis)));
  w.key("center_m", vec3(d.center_m));
  w.key("walls", toml_string(d.walls == WallModel::analytic ? "analytic" : "mesh"));
  if (d.walls == WallModel::analytic) {
    w.key("wall_material", toml_string(d.wall_material));
    w.key("back_wall_rotates", boolean(d.back_wall_rotates));
    w.key("front_wall_rotates", boolean(d.front_wall_rotates));
  }
  for (const auto& m : d.meshes) {
    w.table_entry("drum.mesh");
    w.key("name", toml_string(m.name));
    w.key("file", toml_string(m.file.string()));
    w.key("scale", number(m.scale));
    w.key("rotate_axis", vec3(m.rotate_axis));
    w.key("rotate_angle_deg", number(m.rotate_angle_deg));
    w.key("translate_m", vec3(m.translate_m));
    w.key("rotates_with_drum", boolean(m.rotates_with_drum));
    w.key("material", toml_string(m.material));
  }
}

void write_materials(Writer& w, const MaterialsSpec& m) {
  w.table("materials");
  w.key("rolling_model", toml_string(to_string(m.rolling_model)));
  w.key("limit_force", boolean(m.limit_force));
  w.key("wall_rolling_relative", boolean(m.wall_rolling_relative));
  for (const auto& t : m.types) {
    w.table("materials.types." + t.name);
    w.key("kind", toml_string(t.kind == MaterialKind::particle ? "particle" : "wall"));
    if (t.kind == MaterialKind::particle) w.key("density_kg_m3", number(t.density_kg_m3));
    w.key("youngs_modulus_pa", number(t.youngs_modulus_pa));
    w.key("poisson_ratio", number(t.poisson_ratio));
  }
  for (const auto& p : m.pairs) {
    w.table(fmt::format("materials.pair.{}.{}", p.a, p.b));
    w.key("restitution", number(p.restitution));
    w.key("mu", number(p.mu));
    w.key("mu_r", number(p.mu_r));
  }
}

void write_particles(Writer& w, const ParticlesSpec& p) {
  w.table("particles");
  switch (p.size_model) {
    case SizeModel::constant:
      w.key("type", toml_string(p.classes.front().type));
      w.key("radius_m", number(p.classes.front().radius_m));
      break;
    case SizeModel::discrete:
      w.key("fractions_by", toml_string(to_string(p.basis)));
      for (const auto& c : p.classes) {
        w.table_entry("particles.class");
        w.key("type", toml_string(c.type));
        w.key("radius_m", number(c.radius_m));
        w.key("fraction", number(c.fraction));
      }
      break;
    case SizeModel::sieve:
      w.key("type", toml_string(p.classes.front().type));
      w.table("particles.sieve");
      w.key("openings_m", list(p.sieve.openings_m));
      w.key("retained_mass_fraction", list(p.sieve.retained_mass_fraction));
      break;
  }
}

void write_fill(Writer& w, const FillSpec& f) {
  w.table("fill");
  switch (f.target) {
    case FillTarget::fill_fraction: w.key("fill_fraction", number(f.fill_fraction)); break;
    case FillTarget::bulk_volume: w.key("bulk_volume_m3", number(f.bulk_volume_m3)); break;
    case FillTarget::mass: w.key("mass_kg", number(f.mass_kg)); break;
    case FillTarget::particle_count: w.key("particle_count", fmt::format("{}", f.particle_count)); break;
  }
  if (f.target == FillTarget::fill_fraction || f.target == FillTarget::bulk_volume) {
    w.key("solid_fraction", number(f.solid_fraction));
  }
  w.key("arrangement", toml_string(to_string(f.arrangement)));
}

void write_run(Writer& w, const CaseSpec& c) {
  w.table("rotation");
  w.key("speed_rpm", number(c.rotation.speed_rpm));
  w.key("ramp_up_s", number(c.rotation.ramp_up_s));
  if (!c.rotation.step_up_rpm.empty()) w.key("step_up_rpm", list(c.rotation.step_up_rpm));
  if (c.rotation.length == RunLength::revolutions) {
    w.key("revolutions", number(c.rotation.revolutions));
  } else {
    w.key("duration_s", number(c.rotation.duration_s));
  }
  w.key("allow_supercritical", boolean(c.rotation.allow_supercritical));
  w.key("start_tilt_deg", number(c.rotation.start_tilt_deg));
  w.table("timestep");
  if (c.timestep.rule == TimestepRule::explicit_dt) {
    w.key("dt_s", number(c.timestep.dt_s));
  } else {
    w.key("rayleigh_fraction", number(c.timestep.rayleigh_fraction));
  }
  w.key("force", boolean(c.timestep.force));
  w.table("settling");
  w.key("ke_per_particle_j", number(c.settling.ke_per_particle_j));
  w.key("max_time_s", number(c.settling.max_time_s));
  w.key("stiffness_factor", number(c.settling.stiffness_factor));
  w.table("neighbor");
  w.key("skin_m", number(c.neighbor.skin_m));
  w.table("gravity");
  w.key("acceleration_m_s2", vec3(c.gravity.acceleration_m_s2));
}

void write_outputs(Writer& w, const OutputSpec& o, const EarlyStopSpec& e) {
  w.table("output");
  w.key("vtk_interval_s", number(o.vtk_interval_s));
  w.key("series_interval_s", number(o.series_interval_s));
  w.key("angle_interval_s", number(o.angle_interval_s));
  w.key("images", boolean(o.images));
  w.key("vtk_format", toml_string(o.vtk_ascii ? "ascii" : "binary"));
  if (!e.enabled) return;
  w.table("early_stop");
  w.key("standard_error_deg", number(e.standard_error_deg));
  w.key("min_rotation_s", number(e.min_rotation_s));
  if (e.min_after_step_s) w.key("min_after_step_s", number(*e.min_after_step_s));
  w.key("min_cycles", std::to_string(e.min_cycles));
}

}  // namespace

std::string to_toml(const CaseSpec& spec) {
  Writer w;
  w.stream() << "# Effective grancal case (defaults and --set overrides applied); see docs/CASE_FILE.md.\n";
  write_info(w, spec.info);
  write_drum(w, spec.drum);
  write_materials(w, spec.materials);
  write_particles(w, spec.particles);
  write_fill(w, spec.fill);
  write_run(w, spec);
  write_outputs(w, spec.output, spec.early_stop);
  return w.str();
}

}  // namespace grancal::spec
