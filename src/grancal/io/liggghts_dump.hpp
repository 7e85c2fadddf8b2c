#pragma once
// Reader for LIGGGHTS / LAMMPS `dump custom` text files, so that users of those codes can
// measure their own runs with grancal. A file holds one or several timesteps:
//   ITEM: TIMESTEP / <step>
//   ITEM: NUMBER OF ATOMS / <n>
//   ITEM: BOX BOUNDS ... / three lines (ignored)
//   ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius ...
//   <n> lines of values
// Columns are taken from the ATOMS header, in any order; unknown columns are ignored.
// Needed: id, x, y, z (or xu, yu, zu) and radius. Optional: type (default 1), vx vy vz
// (default 0), omegax omegay omegaz, fx fy fz (all three or none).
#include <filesystem>
#include <vector>

#include "grancal/io/snapshot.hpp"

namespace grancal::io {

// Snapshots in file order; time = timestep * dt (dt in s, > 0). Throws
// grancal::InputError (file:line) naming a missing column, a short line, a bad number or
// a wrong atom count, and grancal::Error for a file that cannot be read or holds no step.
std::vector<Snapshot> read_liggghts_dump(const std::filesystem::path& path, double dt);

// All snapshots of several files, sorted by time (stable for equal times).
std::vector<Snapshot> read_liggghts_dumps(const std::vector<std::filesystem::path>& paths, double dt);

}  // namespace grancal::io
