#include "grancal/drum/bed.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>

#include "grancal/core/atomic_file.hpp"
#include "grancal/core/binary_io.hpp"
#include "grancal/core/error.hpp"
#include "grancal/io/liggghts_dump.hpp"

namespace grancal::drum {
namespace {
constexpr std::uint32_t bed_magic = 0x47434244;  // "GCBD"
constexpr std::uint32_t bed_version = 1;

bool is_liggghts_dump(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string first;
  std::getline(in, first);
  return first.rfind("ITEM: TIMESTEP", 0) == 0;
}

// The last timestep of a LIGGGHTS dump as the bed (see bed.hpp).
void read_liggghts_bed(const std::filesystem::path& path, const DrumSetup& setup, State& s) {
  std::vector<io::Snapshot> steps = io::read_liggghts_dump(path, 1.0);  // times unused
  const io::Snapshot& d = steps.back();
  std::vector<int> particle_types;  // LIGGGHTS type k -> case material particle_types[k - 1]
  for (std::size_t m = 0; m < setup.scene.materials.size(); ++m)
    if (!setup.scene.materials[m].is_wall) particle_types.push_back(static_cast<int>(m));
  const Vec3 axis = setup.axis;
  s = State{};
  for (std::size_t i = 0; i < d.size(); ++i) {
    const int t = d.type[i];
    if (t < 1 || t > static_cast<int>(particle_types.size()))
      throw Error(fmt::format("{}: atom {} has LIGGGHTS type {}, but the case has {} particle type(s) (type k is the "
                              "case's k-th particle type)",
                              path.string(), d.id[i], t, particle_types.size()));
    const Vec3 rel = d.position[i] - setup.center;
    const double along = dot(rel, axis), across = norm(rel - axis * along);
    if (across > setup.drum_radius || std::abs(along) > 0.5 * setup.drum_depth)
      throw Error(fmt::format("{}: atom {} at ({:.4g}, {:.4g}, {:.4g}) m lies outside the case's drum (radius {} m, "
                              "depth {} m)",
                              path.string(), d.id[i], d.position[i].x, d.position[i].y, d.position[i].z,
                              setup.drum_radius, setup.drum_depth));
    const int type = particle_types[static_cast<std::size_t>(t - 1)];
    const Vec3 w = d.has_omega() ? d.omega[i] : Vec3{};
    s.particles.add_with_id(static_cast<ParticleId>(d.id[i]), type, d.radius[i], setup.scene.materials[type].density,
                            d.position[i], d.velocity[i], w);
  }
  s.particles_changed();
}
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
  if (is_liggghts_dump(path)) return read_liggghts_bed(path, setup, s);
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
