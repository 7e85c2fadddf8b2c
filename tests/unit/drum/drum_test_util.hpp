#pragma once
// Shared helpers of the drum tests: a SMALL, soft, fast drum case (a few hundred 1 mm
// spheres with Y = 1e6 Pa in a 24 mm drum, so dt can be ~43 us) written inline as TOML, and
// a temporary folder that removes itself. The drum is 6 diameters deep: the angle measurement
// ignores 2 diameters at each end wall.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "grancal/drum/setup.hpp"
#include "grancal/spec/case.hpp"

namespace grancal::drum::testing {

// Line numbers matter: the error tests cite them.
inline const std::string small_case =
    "[case]\n"                               // 1
    "name = \"tiny\"\n"                      // 2
    "seed = 3\n"                             // 3
    "[drum]\n"                               // 4
    "inner_diameter_m = 0.024\n"             // 5
    "depth_m = 0.012\n"                      // 6
    "[materials.types.particle]\n"           // 7
    "kind = \"particle\"\n"                  // 8
    "density_kg_m3 = 1570.0\n"               // 9
    "youngs_modulus_pa = 1.0e6\n"            // 10
    "poisson_ratio = 0.25\n"                 // 11
    "[materials.types.wall]\n"               // 12
    "kind = \"wall\"\n"                      // 13
    "youngs_modulus_pa = 1.0e6\n"            // 14
    "poisson_ratio = 0.25\n"                 // 15
    "[materials.pair.particle.particle]\n"   // 16
    "restitution = 0.3\n"                    // 17
    "mu = 0.5\n"                             // 18
    "mu_r = 0.3\n"                           // 19
    "[materials.pair.particle.wall]\n"       // 20
    "restitution = 0.3\n"                    // 21
    "mu = 0.5\n"                             // 22
    "mu_r = 0.0\n"                           // 23
    "[particles]\n"                          // 24
    "radius_m = 0.001\n"                     // 25
    "[fill]\n"                               // 26
    "fill_fraction = 0.3\n"                  // 27
    "[rotation]\n"                           // 28
    "speed_rpm = 50\n"                       // 29
    "duration_s = 0.3\n"                     // 30
    "[timestep]\n"                           // 31
    "rayleigh_fraction = 0.2\n"              // 32
    "[settling]\n"                           // 33
    "ke_per_particle_j = 2e-11\n"            // 34
    "max_time_s = 0.25\n"                    // 35
    "[output]\n"                             // 36
    "series_interval_s = 0.01\n"             // 37
    "angle_interval_s = 0.01\n";             // 38

inline DrumSetup small_setup(const std::vector<std::string>& overrides = {}, const std::string& text = small_case,
                             const std::string& name = "tiny.toml") {
  return make_setup(spec::parse_case(text, name, overrides));
}

// A fresh, empty folder under the system temp folder, removed when the object goes.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("grancal-drum-" + tag + "-" + std::to_string(rd()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace grancal::drum::testing
