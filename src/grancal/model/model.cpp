#include "grancal/model/model.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "grancal/core/error.hpp"
#include "grancal/mesh/mesh_query.hpp"
#include "grancal/mesh/motion.hpp"

namespace grancal {
namespace {

void require_type(const std::string& what, int t, int types) {
  if (t < 0 || t >= types) throw ParameterError(what, fmt::format("type index {} does not exist (types: {})", t, types));
}

Vec3 unit_or_throw(const std::string& what, const Vec3& v) {
  const double n = norm(v);
  if (!isfinite(v) || !(n > 0.0)) throw ParameterError(what, "must be a finite non-zero vector");
  return v / n;
}

void validate_spin(const std::string& what, const Spin& s) {
  if (!std::isfinite(s.omega)) throw ParameterError(what + " omega", s.omega, "a finite angular speed");
  require_non_negative(what + " ramp_time", s.ramp_time);
  if (!std::isfinite(s.omega_from)) throw ParameterError(what + " omega_from", s.omega_from, "a finite angular speed");
  require_non_negative(what + " start_time", s.start_time);
}

}  // namespace

Model compile_model(const SceneSpec& spec) {
  Model m;
  const int types = static_cast<int>(spec.materials.size());
  if (types == 0) throw ParameterError("materials", "at least one material is needed");
  for (const Material& mat : spec.materials) validate(mat);
  m.materials = spec.materials;
  m.pairs = PairTable(types);
  m.pair_defined.assign(static_cast<std::size_t>(types), std::vector<bool>(static_cast<std::size_t>(types), false));
  for (const auto& p : spec.pairs) {
    require_type("pair", p.a, types);
    require_type("pair", p.b, types);
    const std::string name = spec.materials[p.a].name + "-" + spec.materials[p.b].name;
    validate(p.coefficients, name);
    if (spec.materials[p.a].is_wall && spec.materials[p.b].is_wall)
      throw ParameterError("pair " + name, "a pair of two walls never touches");
    m.pairs.set(p.a, p.b, make_pair_constants(spec.materials[p.a], spec.materials[p.b], p.coefficients));
    m.pair_defined[p.a][p.b] = m.pair_defined[p.b][p.a] = true;
  }
  for (int a = 0; a < types; ++a)
    for (int b = a; b < types; ++b)
      if (!spec.materials[a].is_wall && !spec.materials[b].is_wall && !m.pair_defined[a][b])
        throw ParameterError("pair " + spec.materials[a].name + "-" + spec.materials[b].name, "is not defined");

  m.law = spec.law;
  if (!isfinite(spec.gravity)) throw ParameterError("gravity", "must be finite");
  m.gravity = spec.gravity;
  if (spec.dt != 0.0) require_positive("dt", spec.dt);
  m.dt = spec.dt;
  require_non_negative("neighbor skin", spec.neighbor.skin);
  m.neighbor = spec.neighbor;

  auto require_wall_pairs = [&](int wall_type, const std::string& what) {
    require_type(what, wall_type, types);
    for (int a = 0; a < types; ++a)
      if (!spec.materials[a].is_wall && !m.pair_defined[a][wall_type])
        throw ParameterError("pair " + spec.materials[a].name + "-" + spec.materials[wall_type].name,
                             "is not defined (needed by " + what + ")");
  };
  for (std::size_t k = 0; k < spec.planes.size(); ++k) {
    PlaneWall w = spec.planes[k];
    const std::string what = fmt::format("plane wall {}", k);
    if (!isfinite(w.point)) throw ParameterError(what + " point", "must be finite");
    w.normal = unit_or_throw(what + " normal", w.normal);
    validate_spin(what, w.spin);
    require_wall_pairs(w.type, what);
    m.planes.push_back(w);
  }
  for (std::size_t k = 0; k < spec.cylinders.size(); ++k) {
    CylinderWall w = spec.cylinders[k];
    const std::string what = fmt::format("cylinder wall {}", k);
    if (!isfinite(w.center)) throw ParameterError(what + " center", "must be finite");
    w.axis = unit_or_throw(what + " axis", w.axis);
    require_positive(what + " radius", w.radius);
    require_positive(what + " half_length", w.half_length);
    validate_spin(what, w.spin);
    require_wall_pairs(w.type, what);
    m.cylinders.push_back(w);
  }
  for (std::size_t k = 0; k < spec.meshes.size(); ++k) {
    const MeshWall& w = spec.meshes[k];
    const std::string what = "mesh wall '" + w.name + "'";
    if (!w.query || !w.motion) throw ParameterError(what, "has no geometry or motion");
    require_wall_pairs(w.type, what);
    m.meshes.push_back(w);
    const mesh::MeshMotion& motion = *w.motion;
    m.meshes.back().max_wall_speed =
        std::max(std::abs(motion.omega), std::abs(motion.omega_from)) *
            w.query->max_distance_from_line(motion.axis_point, motion.axis) +
        norm(motion.velocity);
  }
  return m;
}

}  // namespace grancal
