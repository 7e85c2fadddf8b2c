#pragma once
// The whole mutable state as bytes: particles, contact histories (pairs, walls, meshes),
// neighbour-list bookkeeping, time and step. Reading it back and stepping on gives the same
// trajectory as never having stopped (same operations in the same order).
#include "grancal/core/binary_io.hpp"
#include "grancal/sim/state.hpp"

namespace grancal {

void write_state(BinaryWriter& out, const State& s);
// Throws grancal::Error naming the source on a truncated or foreign file.
void read_state(BinaryReader& in, State& s);

}  // namespace grancal
