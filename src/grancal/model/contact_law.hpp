#pragma once
// Which sub-model fills each role of the contact law (PHYSICS.md). The normal (Hertz with
// viscoelastic damping) and tangential (Mindlin spring with history and Coulomb cap) roles
// have one model each; rolling resistance has three.

namespace grancal {

enum class RollingModel { none, cdt, epsd2 };

struct ContactLaw {
  RollingModel rolling = RollingModel::epsd2;
  // Clamp F_n >= 0 (LIGGGHTS `limitForce on`). Off by default, as in LIGGGHTS.
  bool limit_force = false;
  // Wall rolling: LIGGGHTS uses w_r = w_i; with this set, w_r = w_i - Omega_wall.
  bool wall_rolling_relative = false;
};

const char* to_string(RollingModel m);

}  // namespace grancal
