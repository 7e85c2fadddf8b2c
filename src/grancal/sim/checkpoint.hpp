#pragma once
// The whole mutable state as bytes: particles, contact histories (pairs, walls, meshes),
// neighbour-list bookkeeping, time and step. Reading it back and stepping on gives the same
// trajectory as never having stopped (same operations in the same order).
#include <string>

#include "grancal/core/binary_io.hpp"
#include "grancal/model/model.hpp"
#include "grancal/sim/state.hpp"

namespace grancal {

void write_state(BinaryWriter& out, const State& s);
// Throws grancal::Error naming the source on a truncated, foreign or inconsistent state:
// array lengths that disagree, pair-list rows or partners outside the particle arrays,
// mesh contact counts past their slots, non-positive radii or masses, non-finite
// positions. `s` is left untouched when it throws.
void read_state(BinaryReader& in, State& s);
// The checks that need the model: particle types, wall and mesh history sizes, mesh
// indices. Throws grancal::Error naming the source.
void check_state(const Model& model, const State& s, const std::string& source);

}  // namespace grancal
