// [materials]: material types, type-pair coefficients and contact options.
#include <algorithm>
#include <cctype>
#include <fmt/format.h>
#include <map>
#include <set>
#include <tuple>

#include "grancal/spec/parse_sections.hpp"

namespace grancal::spec::detail {

namespace {

constexpr const char* types_hint = "material types are written [materials.types.NAME]";
constexpr const char* pairs_hint = "pairs are written [materials.pair.TYPE_A.TYPE_B]";

MaterialType read_type(const std::string& name, TableReader& t) {
  if (!is_plain_name(name)) {
    t.fail(fmt::format("material type name '{}' may hold only letters, digits, '_' and '-'", name));
  }
  MaterialType m;
  m.name = name;
  m.where = t.where();
  m.kind = static_cast<MaterialKind>(t.choice("kind", {"particle", "wall"}));
  if (m.kind == MaterialKind::particle) {
    m.density_kg_m3 = t.number("density_kg_m3", positive);
  } else {
    t.forbid("density_kg_m3", "not used for a wall type (walls have infinite mass); remove it");
  }
  m.youngs_modulus_pa = t.number("youngs_modulus_pa", positive);
  m.poisson_ratio = t.number("poisson_ratio", poisson);
  t.finish();
  return m;
}

PairSpec read_pair(const std::string& a, const std::string& b, TableReader& t, const MaterialsSpec& materials) {
  for (const auto& name : {a, b}) {
    if (materials.find_type(name) == nullptr) {
      t.fail(fmt::format("pair [{}]: '{}' is not a material type defined in [materials.types]", t.path(), name));
    }
  }
  if (materials.find_type(a)->kind == MaterialKind::wall && materials.find_type(b)->kind == MaterialKind::wall) {
    t.fail(fmt::format("pair [{}]: two wall types never touch; remove it", t.path()));
  }
  PairSpec p;
  p.a = std::min(a, b);
  p.b = std::max(a, b);
  p.where = t.where();
  p.restitution = t.number("restitution", unit_open_closed);
  p.mu = t.number("mu", non_negative);
  p.mu_r = materials.rolling_model == RollingModel::none ? t.number_or("mu_r", 0.0, non_negative)
                                                          : t.number("mu_r", non_negative);
  t.finish();
  return p;
}

std::vector<PairSpec> read_pairs(TableReader& pair_table, const MaterialsSpec& materials) {
  std::vector<PairSpec> pairs;
  for (auto& [a, ta] : pair_table.child_tables(pairs_hint)) {
    for (auto& [b, tab] : ta.child_tables(pairs_hint)) {
      PairSpec p = read_pair(a, b, tab, materials);
      for (const auto& q : pairs) {
        if (q.a == p.a && q.b == p.b) {
          tab.fail(fmt::format("pair {}.{} is defined twice (also at {}); a.b and b.a are the same pair", a, b,
                               q.where.str()));
        }
      }
      pairs.push_back(std::move(p));
    }
    ta.finish();
  }
  pair_table.finish();
  std::sort(pairs.begin(), pairs.end(),
            [](const PairSpec& x, const PairSpec& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  return pairs;
}

}  // namespace

bool is_plain_name(std::string_view name) {
  if (name.empty()) return false;
  for (char c : name) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '_' && c != '-') return false;
  }
  return true;
}

MaterialsSpec read_materials(TableReader& root) {
  TableReader t = root.table("materials");
  MaterialsSpec m;
  m.where = t.where();
  m.rolling_model = static_cast<RollingModel>(t.choice_or("rolling_model", {"epsd2", "cdt", "none"}, 0));
  m.limit_force = t.boolean_or("limit_force", false);
  m.wall_rolling_relative = t.boolean_or("wall_rolling_relative", false);
  TableReader types = t.table("types");
  for (auto& [name, tt] : types.child_tables(types_hint)) m.types.push_back(read_type(name, tt));
  types.finish();
  if (m.types.empty()) types.fail("[materials.types] defines no material type");
  std::sort(m.types.begin(), m.types.end(),
            [](const MaterialType& x, const MaterialType& y) { return x.name < y.name; });
  TableReader pair_table = t.table("pair");
  m.pairs = read_pairs(pair_table, m);
  t.finish();
  return m;
}

void check_materials_used(const CaseSpec& spec) {
  std::set<std::string> used;
  for (const auto& c : spec.particles.classes) used.insert(c.type);
  if (spec.drum.walls == WallModel::analytic) used.insert(spec.drum.wall_material);
  for (const auto& mesh : spec.drum.meshes) used.insert(mesh.material);
  for (const auto& type : spec.materials.types) {
    if (!used.contains(type.name)) {
      throw InputError(type.where, fmt::format("material type '{}' is defined but not used by {}", type.name,
                                               type.kind == MaterialKind::particle ? "[particles]" : "[drum]"));
    }
  }
}

void check_pairs_complete(const CaseSpec& spec) {
  const auto& types = spec.materials.types;
  for (std::size_t i = 0; i < types.size(); ++i) {
    for (std::size_t j = i; j < types.size(); ++j) {
      const bool both_walls = types[i].kind == MaterialKind::wall && types[j].kind == MaterialKind::wall;
      if (both_walls || spec.materials.find_pair(types[i].name, types[j].name) != nullptr) continue;
      throw InputError(spec.materials.where,
                       fmt::format("missing [materials.pair.{}.{}]: types '{}' and '{}' can touch, so their "
                                   "restitution, mu and mu_r must be given",
                                   types[i].name, types[j].name, types[i].name, types[j].name));
    }
  }
}

}  // namespace grancal::spec::detail
