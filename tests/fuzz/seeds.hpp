#pragma once
// Seeds shared by the targets: the example files of the repository (when its source folder
// is known) and the small drum case of the CLI tests.
#include <filesystem>
#include <string>
#include <vector>

#include "fuzz_target.hpp"

namespace grancal::fuzz {

// The small soft drum of tests/cli/run/tiny.toml.
inline const std::string tiny_case = R"(
[case]
name = "tiny"
seed = 3
[drum]
inner_diameter_m = 0.024
depth_m = 0.012
[materials.types.particle]
kind = "particle"
density_kg_m3 = 1570.0
youngs_modulus_pa = 1.0e6
poisson_ratio = 0.25
[materials.types.wall]
kind = "wall"
youngs_modulus_pa = 1.0e6
poisson_ratio = 0.25
[materials.pair.particle.particle]
restitution = 0.3
mu = 0.5
mu_r = 0.3
[materials.pair.particle.wall]
restitution = 0.3
mu = 0.5
mu_r = 0.0
[particles]
radius_m = 0.001
[fill]
fill_fraction = 0.3
[rotation]
speed_rpm = 50
duration_s = 0.2
[timestep]
rayleigh_fraction = 0.2
[settling]
ke_per_particle_j = 2e-11
max_time_s = 0.25
[output]
series_interval_s = 0.01
angle_interval_s = 0.01
vtk_interval_s = 0.05
)";

// Files of the source tree whose names end in `suffix` under `folder` (relative to the
// repository root); empty when the source folder is not known.
inline std::vector<std::string> source_files(const std::string& folder, const std::string& suffix) {
  std::vector<std::string> out;
#ifdef GRANCAL_FUZZ_SOURCE_DIR
  const std::filesystem::path dir = std::filesystem::path(GRANCAL_FUZZ_SOURCE_DIR) / folder;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(read_bytes(e.path()));
  }
#else
  (void)folder;
  (void)suffix;
#endif
  return out;
}

}  // namespace grancal::fuzz
