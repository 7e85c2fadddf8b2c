// load_case / parse_case: TOML text -> overrides -> section readers -> cross-checks.
#include "grancal/spec/case.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "grancal/core/constants.hpp"
#include "grancal/spec/overrides.hpp"
#include "grancal/spec/parse_sections.hpp"

namespace grancal::spec {

namespace detail {
namespace {

toml::table parse_document(std::string_view text, const std::string& source_name) {
  try {
    return toml::parse(text, std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    throw InputError(to_where(e.source(), source_name), fmt::format("TOML syntax error: {}", e.description()));
  }
}

CaseSpec read_case(const toml::table& root, const std::string& source_name, const std::filesystem::path& base_dir,
                   KeyRegistry& keys) {
  TableReader r = root_reader(root, source_name, keys);
  CaseSpec spec;
  spec.info = read_info(r, std::filesystem::path(source_name).stem().string());
  spec.materials = read_materials(r);
  spec.drum = read_drum(r, base_dir, spec.materials);
  spec.particles = read_particles(r, spec.materials);
  spec.fill = read_fill(r, spec.drum, spec.particles);
  spec.rotation = read_rotation(r);
  spec.timestep = read_timestep(r);
  spec.settling = read_settling(r);
  spec.neighbor = read_neighbor(r, spec.particles);
  spec.gravity = read_gravity(r, spec.drum);
  spec.output = read_output(r);
  spec.early_stop = read_early_stop(r);
  r.finish();
  check_materials_used(spec);
  check_pairs_complete(spec);
  check_speed(spec);
  return spec;
}

CaseSpec parse_with_keys(std::string_view text, const std::string& source_name,
                         const std::vector<std::string>& overrides, KeyRegistry& keys) {
  toml::table root = parse_document(text, source_name);
  apply_overrides(root, overrides);
  const std::filesystem::path base_dir = std::filesystem::absolute(std::filesystem::path(source_name)).parent_path();
  return read_case(root, source_name, base_dir, keys);
}

}  // namespace
}  // namespace detail

CaseSpec parse_case(std::string_view toml_text, std::string source_name, const std::vector<std::string>& set_overrides) {
  detail::KeyRegistry keys;
  return detail::parse_with_keys(toml_text, source_name, set_overrides, keys);
}

CaseSpec load_case(const std::filesystem::path& file, const std::vector<std::string>& set_overrides) {
  std::ifstream in(file, std::ios::binary);
  SourceLocation where;
  where.file = file.string();
  if (!in) throw InputError(where, "cannot open the case file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(where, "cannot read the case file");
  return parse_case(text.str(), file.string(), set_overrides);
}

std::vector<std::string> valid_keys(const CaseSpec& spec) {
  detail::KeyRegistry keys;
  detail::parse_with_keys(to_toml(spec), "valid_keys.toml", {}, keys);
  return {keys.values.begin(), keys.values.end()};
}

double DrumSpec::volume_m3() const { return pi * radius_m() * radius_m() * depth_m; }

const MaterialType* MaterialsSpec::find_type(std::string_view name) const {
  for (const auto& t : types) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

const PairSpec* MaterialsSpec::find_pair(std::string_view a, std::string_view b) const {
  for (const auto& p : pairs) {
    if ((p.a == a && p.b == b) || (p.a == b && p.b == a)) return &p;
  }
  return nullptr;
}

double ParticlesSpec::min_radius_m() const {
  double r = classes.empty() ? 0.0 : classes.front().radius_m;
  for (const auto& c : classes) r = std::min(r, c.radius_m);
  return r;
}

double ParticlesSpec::max_radius_m() const {
  double r = 0.0;
  for (const auto& c : classes) r = std::max(r, c.radius_m);
  return r;
}

double RotationSpec::omega_rad_s() const { return 2.0 * pi * speed_rpm / 60.0; }

double RotationSpec::run_time_s() const { return stage_time_s(speed_rpm, 0.0); }

double RotationSpec::stage_time_s(double rpm, double from_rpm) const {
  if (length == RunLength::duration) return duration_s;
  // Linear ramp from omega_0 to omega over T_r: theta(t) = omega_0 t + (omega - omega_0) t^2 / (2 T_r)
  // for t <= T_r, then theta = (omega_0 + omega) T_r / 2 + omega (t - T_r). Solve theta = 2 pi N for t.
  const double omega = 2.0 * pi * rpm / 60.0, omega_0 = 2.0 * pi * from_rpm / 60.0;
  const double theta = 2.0 * pi * revolutions;
  const double theta_ramp = 0.5 * (omega_0 + omega) * ramp_up_s;
  if (theta > theta_ramp) return ramp_up_s + (theta - theta_ramp) / omega;
  if (omega_0 == 0.0) return std::sqrt(2.0 * ramp_up_s * theta / omega);
  const double a = 0.5 * (omega - omega_0) / ramp_up_s;  // a t^2 + omega_0 t - theta = 0
  return a > 0.0 ? (-omega_0 + std::sqrt(omega_0 * omega_0 + 4.0 * a * theta)) / (2.0 * a) : theta / omega_0;
}

std::vector<double> RotationSpec::stage_rpm() const {
  std::vector<double> out{speed_rpm};
  out.insert(out.end(), step_up_rpm.begin(), step_up_rpm.end());
  return out;
}

std::string_view to_string(Axis v) {
  switch (v) {
    case Axis::x: return "x";
    case Axis::y: return "y";
    case Axis::z: return "z";
  }
  return "?";
}

std::string_view to_string(RollingModel v) {
  switch (v) {
    case RollingModel::epsd2: return "epsd2";
    case RollingModel::cdt: return "cdt";
    case RollingModel::none: return "none";
  }
  return "?";
}

std::string_view to_string(Arrangement v) {
  return v == Arrangement::random ? "random" : "segregated_halves";
}

std::string_view to_string(FractionBasis v) { return v == FractionBasis::mass ? "mass" : "number"; }

}  // namespace grancal::spec
