#pragma once
// Settled beds: the particles of a settled fill (ids, types, radii, positions, velocities),
// so that other runs of the same case (other frictions, other speeds) start from them.
#include <filesystem>

#include "grancal/drum/setup.hpp"
#include "grancal/sim/state.hpp"

namespace grancal::drum {

void write_bed(const std::filesystem::path& path, const DrumSetup& setup, const State& state);
// Throws grancal::Error if the file is not a bed, or its types or drum do not match the case.
void read_bed(const std::filesystem::path& path, const DrumSetup& setup, State& state);

}  // namespace grancal::drum
