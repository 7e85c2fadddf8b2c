#pragma once
// Per-contact history (PHYSICS.md): the tangential spring s and the EPSD2 rolling spring M.
// Created at zero when a contact starts, deleted when it ends.
#include "grancal/core/vec3.hpp"

namespace grancal {

struct PairHistory {
  Vec3 shear;  // tangential spring s
  Vec3 roll;   // EPSD2 rolling spring M
};

}  // namespace grancal
