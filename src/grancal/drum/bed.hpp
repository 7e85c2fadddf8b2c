#pragma once
// Settled beds: the particles of a settled fill (ids, types, radii, positions, velocities),
// so that other runs of the same case (other frictions, other speeds) start from them.
#include <filesystem>

#include "grancal/drum/setup.hpp"
#include "grancal/sim/state.hpp"

namespace grancal::drum {

void write_bed(const std::filesystem::path& path, const DrumSetup& setup, const State& state);
// Reads a bed written by write_bed, or the last timestep of a LIGGGHTS `dump custom` text
// file (recognised by its first line, "ITEM: TIMESTEP"; columns as io/liggghts_dump.hpp),
// so that a grancal run can start from the very bed a LIGGGHTS run settled. In a dump,
// LIGGGHTS atom type k is the case's k-th particle type (declaration order) and missing
// angular velocities are zero. Throws grancal::Error if the file is not a bed, if its types
// do not match the case, or if its drum or a particle centre lies outside the case's drum.
void read_bed(const std::filesystem::path& path, const DrumSetup& setup, State& state);

}  // namespace grancal::drum
