#include "grancal/sim/rigid_turn.hpp"

#include <cmath>
#include <fmt/format.h>

#include "grancal/core/error.hpp"

namespace grancal {

void turn_rigidly(State& s, const Vec3& point, const Vec3& axis, double angle) {
  if (!(std::abs(norm(axis) - 1.0) < 1e-9)) throw Error(fmt::format("turn_rigidly: the axis must be a unit vector (|axis| = {})", norm(axis)));
  if (!std::isfinite(angle)) throw Error("turn_rigidly: the angle is not finite");
  if (angle == 0.0) return;
  // Rodrigues' rotation R v = v cos a + (k x v) sin a + k (k . v)(1 - cos a)
  const auto turn = [&](const Vec3& v) { return rotate(v, axis, angle); };
  const auto turn_history = [&](PairHistory& h) {
    h.shear = turn(h.shear);
    h.roll = turn(h.roll);
  };
  ParticleStore& p = s.particles;
  for (int i = 0; i < p.size(); ++i) {
    p.x[i] = point + turn(p.x[i] - point);
    p.v[i] = turn(p.v[i]);
    p.w[i] = turn(p.w[i]);
  }
  for (PairHistory& h : s.pairs.history) turn_history(h);
  for (PairHistory& h : s.wall_history) turn_history(h);
  for (MeshContactSlot& m : s.mesh_slots) {
    m.normal = turn(m.normal);
    turn_history(m.history);
  }
  for (MeshClearance& c : s.mesh_clearance) c.gap = -1.0;  // the meshes may not have turned alike
  // the cell grid no longer matches: rebuild, carrying the histories; the forces, torques and
  // wall loads are recomputed from the turned state before they are used
  s.particles_changed();
}

}  // namespace grancal
