#include "grancal/drum/bed.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>

#include "grancal/core/atomic_file.hpp"
#include "grancal/core/binary_io.hpp"
#include "grancal/core/error.hpp"

namespace grancal::drum {
namespace {
constexpr std::uint32_t bed_magic = 0x47434244;  // "GCBD"
constexpr std::uint32_t bed_version = 1;
}  // namespace

void write_bed(const std::filesystem::path& path, const DrumSetup& setup, const State& s) {
  write_file_atomically(path, [&](std::ostream& out) {
    BinaryWriter w(out);
    w.value(bed_magic);
    w.value(bed_version);
    w.value(setup.drum_radius);
    w.value(setup.drum_depth);
    w.value(static_cast<std::uint64_t>(setup.type_names.size()));
    for (const std::string& t : setup.type_names) w.string(t);
    const ParticleStore& p = s.particles;
    w.vector(p.id); w.vector(p.type); w.vector(p.radius); w.vector(p.x); w.vector(p.v); w.vector(p.w);
  });
}

void read_bed(const std::filesystem::path& path, const DrumSetup& setup, State& s) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open the settled bed " + path.string());
  BinaryReader r(in, path.string());
  if (r.value<std::uint32_t>() != bed_magic) throw Error(path.string() + ": not a grancal settled bed");
  if (r.value<std::uint32_t>() != bed_version) throw Error(path.string() + ": bed written by another grancal version");
  const double radius = r.value<double>(), depth = r.value<double>();
  if (std::abs(radius - setup.drum_radius) > 1e-9 * radius || std::abs(depth - setup.drum_depth) > 1e-9 * depth)
    throw Error(fmt::format("{}: the bed was settled in a drum of radius {} m and depth {} m, not this case's {} m and {} m",
                            path.string(), radius, depth, setup.drum_radius, setup.drum_depth));
  const auto types = r.value<std::uint64_t>();
  std::vector<std::string> names;
  for (std::uint64_t k = 0; k < types; ++k) names.push_back(r.string());
  if (names != setup.type_names) throw Error(path.string() + ": the bed's material types differ from the case's");
  const auto id = r.vector<ParticleId>();
  const auto type = r.vector<int>();
  const auto rad = r.vector<double>();
  const auto x = r.vector<Vec3>(), v = r.vector<Vec3>(), w = r.vector<Vec3>();
  s = State{};
  for (std::size_t i = 0; i < id.size(); ++i) {
    if (type[i] < 0 || type[i] >= static_cast<int>(setup.scene.materials.size()) || setup.scene.materials[type[i]].is_wall)
      throw Error(path.string() + ": a particle has a type that is not a particle type of the case");
    s.particles.add_with_id(id[i], type[i], rad[i], setup.scene.materials[type[i]].density, x[i], v[i], w[i]);
  }
  s.particles_changed();
}

}  // namespace grancal::drum
