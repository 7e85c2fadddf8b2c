// [drum], [particles] and [fill]: what is in the drum, and how much of it.
#include <cmath>
#include <fmt/format.h>
#include <numeric>
#include <set>

#include "grancal/spec/parse_sections.hpp"

namespace grancal::spec::detail {

namespace {

// Fractions of a size distribution may be rounded as written (e.g. percentages summing to
// 99.9): within this of 1 they are accepted and rescaled to sum to 1 exactly.
constexpr double fraction_sum_tolerance = 1e-3;

std::vector<std::string> type_names(const MaterialsSpec& materials, MaterialKind kind) {
  std::vector<std::string> names;
  for (const auto& t : materials.types) {
    if (t.kind == kind) names.push_back(t.name);
  }
  return names;
}

// The type named by `key`, or the only type of this kind when the key is absent.
std::string type_of_kind(TableReader& t, std::string_view key, const MaterialsSpec& materials, MaterialKind kind) {
  const char* kind_name = kind == MaterialKind::particle ? "particle" : "wall";
  if (auto name = t.optional_string(key)) {
    const MaterialType* type = materials.find_type(*name);
    if (type == nullptr || type->kind != kind) {
      t.fail(key, fmt::format("'{}' is not a {} type defined in [materials.types]", *name, kind_name));
    }
    return *name;
  }
  const auto names = type_names(materials, kind);
  if (names.size() != 1) {
    t.fail(fmt::format("[{}] must name its {} type with {} = \"...\" ({} {} types are defined)", t.path(),
                       kind_name, key, names.size(), kind_name));
  }
  return names.front();
}

MeshSpec read_mesh(TableReader& t, const std::filesystem::path& base_dir, const MaterialsSpec& materials,
                   const std::optional<std::string>& default_material) {
  MeshSpec m;
  m.where = t.where();
  m.where_file = t.where("file");
  const std::string file = t.string("file");
  if (file.empty()) t.fail("file", "expected the path of an STL file");
  m.file = (base_dir / file).lexically_normal();
  m.name = t.optional_string("name").value_or(std::filesystem::path(file).stem().string());
  m.scale = t.number_or("scale", 1.0, positive);
  m.rotate_axis = t.vec3_or("rotate_axis", m.rotate_axis);
  if (norm(m.rotate_axis) == 0.0) t.fail("rotate_axis", "expected a non-zero vector");
  m.rotate_angle_deg = t.number_or("rotate_angle_deg", 0.0);
  m.translate_m = t.vec3_or("translate_m", Vec3{});
  m.rotates_with_drum = t.boolean("rotates_with_drum");
  m.material = t.has("material") || !default_material
                   ? type_of_kind(t, "material", materials, MaterialKind::wall)
                   : *default_material;
  t.finish();
  return m;
}

std::vector<SizeClass> read_classes(TableReader& t, const MaterialsSpec& materials) {
  std::vector<SizeClass> classes;
  for (auto& ct : t.table_list("class")) {
    SizeClass c;
    c.where = ct.where();
    c.type = type_of_kind(ct, "type", materials, MaterialKind::particle);
    c.radius_m = ct.number("radius_m", positive);
    c.fraction = ct.number("fraction", unit_open_closed);
    ct.finish();
    classes.push_back(std::move(c));
  }
  return classes;
}

void normalise_fractions(std::vector<SizeClass>& classes, const TableReader& t) {
  double sum = 0.0;
  for (const auto& c : classes) sum += c.fraction;
  if (std::abs(sum - 1.0) > fraction_sum_tolerance) {
    t.fail(fmt::format("the fractions of [{}] sum to {}, expected 1 (within {})", t.path(), sum,
                       fraction_sum_tolerance));
  }
  if (std::abs(sum - 1.0) > 1e-12) {
    for (auto& c : classes) c.fraction /= sum;
  }
}

// A sieve table with openings a_0 < a_1 < ... < a_n and retained mass fractions f_0..f_{n-1}:
// class i is the mass that passed sieve a_{i+1} and was retained on sieve a_i. It is
// represented by spheres of the geometric-mean diameter sqrt(a_i a_{i+1}), i.e.
// radius_i = sqrt(a_i a_{i+1}) / 2, carrying mass fraction f_i. Classes with f_i = 0 are
// dropped. (The pan below a_0 and anything above a_n are not represented.)
void read_sieve(TableReader& t, const MaterialsSpec& materials, ParticlesSpec& p) {
  TableReader st = t.table("sieve");
  const std::string type = type_of_kind(t, "type", materials, MaterialKind::particle);
  p.sieve.openings_m = st.number_list("openings_m", positive);
  p.sieve.retained_mass_fraction = st.number_list("retained_mass_fraction", non_negative);
  const auto& a = p.sieve.openings_m;
  const auto& f = p.sieve.retained_mass_fraction;
  if (a.size() < 2) st.fail("openings_m", "expected at least 2 sieve openings (they bound the classes)");
  for (std::size_t i = 1; i < a.size(); ++i) {
    if (!(a[i] > a[i - 1])) st.fail("openings_m", "expected strictly ascending sieve openings");
  }
  if (f.size() + 1 != a.size()) {
    st.fail("retained_mass_fraction",
            fmt::format("expected {} fractions (one per class between consecutive openings), got {}", a.size() - 1,
                        f.size()));
  }
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (f[i] > 0.0) p.classes.push_back({type, 0.5 * std::sqrt(a[i] * a[i + 1]), f[i], st.where()});
  }
  st.finish();
  normalise_fractions(p.classes, st);
  p.basis = FractionBasis::mass;
}

}  // namespace

DrumSpec read_drum(TableReader& root, const std::filesystem::path& base_dir, const MaterialsSpec& materials) {
  TableReader t = root.table("drum");
  DrumSpec d;
  d.where = t.where();
  d.where_inner_diameter = t.where("inner_diameter_m");
  d.where_depth = t.where("depth_m");
  d.inner_diameter_m = t.number("inner_diameter_m", positive);
  d.depth_m = t.number("depth_m", positive);
  d.axis = static_cast<Axis>(t.choice_or("axis", {"x", "y", "z"}, 1));
  d.center_m = t.vec3_or("center_m", Vec3{});
  d.walls = static_cast<WallModel>(t.choice_or("walls", {"analytic", "mesh"}, 0));
  if (d.walls == WallModel::analytic) {
    d.wall_material = type_of_kind(t, "wall_material", materials, MaterialKind::wall);
    d.back_wall_rotates = t.boolean_or("back_wall_rotates", true);
    d.front_wall_rotates = t.boolean_or("front_wall_rotates", true);
    t.forbid("mesh", "[[drum.mesh]] is only used with walls = \"mesh\"");
  } else {
    std::optional<std::string> default_material;
    if (t.has("wall_material")) default_material = type_of_kind(t, "wall_material", materials, MaterialKind::wall);
    t.forbid("back_wall_rotates", "only used with walls = \"analytic\" (meshes say rotates_with_drum)");
    t.forbid("front_wall_rotates", "only used with walls = \"analytic\" (meshes say rotates_with_drum)");
    for (auto& mt : t.table_list("mesh")) d.meshes.push_back(read_mesh(mt, base_dir, materials, default_material));
    if (d.meshes.empty()) t.fail("walls = \"mesh\" needs at least one [[drum.mesh]] entry");
    // The wall material of mesh walls lives in the meshes; keep the record canonical.
    d.wall_material.clear();
  }
  t.finish();
  return d;
}

ParticlesSpec read_particles(TableReader& root, const MaterialsSpec& materials) {
  TableReader t = root.table("particles");
  ParticlesSpec p;
  p.where = t.where();
  p.size_model = static_cast<SizeModel>(t.exactly_one_of({"radius_m", "class", "sieve"}));
  if (p.size_model == SizeModel::constant) {
    const std::string type = type_of_kind(t, "type", materials, MaterialKind::particle);
    p.classes.push_back({type, t.number("radius_m", positive), 1.0, t.where("radius_m")});
    p.basis = FractionBasis::number;
    t.forbid("fractions_by", "only used with [[particles.class]]");
  } else if (p.size_model == SizeModel::discrete) {
    t.forbid("type", "each [[particles.class]] names its own type");
    p.basis = static_cast<FractionBasis>(t.choice("fractions_by", {"mass", "number"}));
    p.classes = read_classes(t, materials);
    normalise_fractions(p.classes, t);
  } else {
    t.forbid("fractions_by", "sieve fractions are always by mass");
    read_sieve(t, materials, p);
  }
  t.finish();
  return p;
}

FillSpec read_fill(TableReader& root, const DrumSpec& drum, const ParticlesSpec& particles) {
  TableReader t = root.table("fill");
  FillSpec f;
  f.where = t.where();
  f.target = static_cast<FillTarget>(t.exactly_one_of({"fill_fraction", "bulk_volume_m3", "mass_kg", "particle_count"}));
  switch (f.target) {
    case FillTarget::fill_fraction: f.fill_fraction = t.number("fill_fraction", unit_open); break;
    case FillTarget::bulk_volume: f.bulk_volume_m3 = t.number("bulk_volume_m3", positive); break;
    case FillTarget::mass: f.mass_kg = t.number("mass_kg", positive); break;
    case FillTarget::particle_count: f.particle_count = t.integer("particle_count", 1); break;
  }
  static constexpr const char* target_keys[] = {"fill_fraction", "bulk_volume_m3", "mass_kg", "particle_count"};
  f.where_target = t.where(target_keys[static_cast<int>(f.target)]);
  if (f.target == FillTarget::bulk_volume && f.bulk_volume_m3 >= drum.volume_m3()) {
    t.fail("bulk_volume_m3", fmt::format("{} m^3 does not fit in the drum ({} m^3)", f.bulk_volume_m3, drum.volume_m3()));
  }
  if (f.target == FillTarget::fill_fraction || f.target == FillTarget::bulk_volume) {
    f.solid_fraction = t.number_or("solid_fraction", f.solid_fraction, unit_open);
  } else {
    t.forbid("solid_fraction", "only used with fill_fraction or bulk_volume_m3");
  }
  f.arrangement = static_cast<Arrangement>(t.choice_or("arrangement", {"random", "segregated_halves"}, 0));
  if (f.arrangement == Arrangement::segregated_halves) {
    std::set<std::string> types;
    for (const auto& c : particles.classes) types.insert(c.type);
    if (types.size() != 2) {
      t.fail("arrangement", fmt::format("\"segregated_halves\" needs exactly 2 particle types, [particles] uses {}",
                                        types.size()));
    }
  }
  t.finish();
  return f;
}

}  // namespace grancal::spec::detail
