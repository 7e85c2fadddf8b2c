#include "grancal/drum/bed.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <unordered_map>

#include "grancal/core/atomic_file.hpp"
#include "grancal/core/binary_io.hpp"
#include "grancal/core/error.hpp"
#include "grancal/io/liggghts_dump.hpp"

namespace grancal::drum {
namespace {
constexpr std::uint32_t bed_magic = 0x47434244;  // "GCBD"
constexpr std::uint32_t bed_version = 2;  // 2: closed by a checksum

// Radii the case allows for each particle type: its size classes' radii, give or take what
// a slightly different source (a LIGGGHTS bed) may hold. The timestep was computed from
// the case's radii: a bed of much smaller particles would be stepped too coarsely.
constexpr double radius_low = 0.8, radius_high = 1.25;

// The bed's particles checked against the case, before any is used: at least one, finite
// values, radii near the case's, centres inside the drum, no two centres (nearly) coincident.
void check_bed(const std::string& src, const DrumSetup& setup, const ParticleStore& p) {
  const int n = p.size();
  if (n == 0) throw Error(src + ": the bed holds no particle");
  std::vector<double> lo(setup.scene.materials.size(), 0.0), hi(setup.scene.materials.size(), 0.0);
  for (const ParticleClass& pc : setup.classes) {
    const auto t = static_cast<std::size_t>(pc.type);
    lo[t] = lo[t] == 0.0 ? pc.radius : std::min(lo[t], pc.radius);
    hi[t] = std::max(hi[t], pc.radius);
  }
  double r_max = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto t = static_cast<std::size_t>(p.type[i]);
    const double r = p.radius[i];
    if (!std::isfinite(r) || !isfinite(p.x[i]) || !isfinite(p.v[i]) || !isfinite(p.w[i]))
      throw Error(fmt::format("{}: particle {} has a non-finite radius, position or velocity", src, p.id[i]));
    if (hi[t] == 0.0)
      throw Error(fmt::format("{}: particle {} is of type '{}', which has no size class in the case", src, p.id[i],
                              setup.type_names[t]));
    if (!(r >= radius_low * lo[t] && r <= radius_high * hi[t]))
      throw Error(fmt::format("{}: particle {} has radius {:.4g} m, but the case's '{}' particles have {:.4g} to {:.4g} m "
                              "(the timestep is computed from the case's radii; accepted: {:.4g} to {:.4g} m)",
                              src, p.id[i], r, setup.type_names[t], lo[t], hi[t], radius_low * lo[t], radius_high * hi[t]));
    const Vec3 rel = p.x[i] - setup.center;
    const double along = dot(rel, setup.axis), across = norm(rel - setup.axis * along);
    if (across > setup.drum_radius || std::abs(along) > 0.5 * setup.drum_depth)
      throw Error(fmt::format("{}: particle {} at ({:.4g}, {:.4g}, {:.4g}) m lies outside the case's drum (radius {} m, "
                              "depth {} m)",
                              src, p.id[i], p.x[i].x, p.x[i].y, p.x[i].z, setup.drum_radius, setup.drum_depth));
    r_max = std::max(r_max, r);
  }
  // centres closer than half the sum of the radii: coincident or deeply overlapping
  // particles, which the contact law would fling apart
  const double cell = 2.0 * r_max;
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  auto key = [&](long a, long b, long c) {
    return (static_cast<std::uint64_t>(a & 0x1fffff) << 42) | (static_cast<std::uint64_t>(b & 0x1fffff) << 21) |
           static_cast<std::uint64_t>(c & 0x1fffff);
  };
  auto cell_of = [&](double v) { return static_cast<long>(std::floor(v / cell)); };
  std::vector<ParticleId> ids = p.id;
  std::sort(ids.begin(), ids.end());
  if (const auto d = std::adjacent_find(ids.begin(), ids.end()); d != ids.end())
    throw Error(fmt::format("{}: particle id {} appears twice", src, *d));
  for (int i = 0; i < n; ++i) {
    const Vec3 rel = p.x[i] - setup.center;
    const long a = cell_of(rel.x), b = cell_of(rel.y), c = cell_of(rel.z);
    for (long da = -1; da <= 1; ++da)
      for (long db = -1; db <= 1; ++db)
        for (long dc = -1; dc <= 1; ++dc) {
          const auto it = grid.find(key(a + da, b + db, c + dc));
          if (it == grid.end()) continue;
          for (int j : it->second)
            if (norm(p.x[i] - p.x[j]) < 0.5 * (p.radius[i] + p.radius[j]))
              throw Error(fmt::format("{}: particles {} and {} overlap by more than half their radii (centres {:.3g} m "
                                      "apart): a damaged or not settled bed",
                                      src, p.id[j], p.id[i], norm(p.x[i] - p.x[j])));
        }
    grid[key(a, b, c)].push_back(i);
  }
}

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
  check_bed(path.string(), setup, s.particles);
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
    w.checksum();
  });
}

void read_bed(const std::filesystem::path& path, const DrumSetup& setup, State& s) {
  if (std::filesystem::is_directory(path))
    throw Error(path.string() + ": is a folder; name the bed file (a --settle-only run writes DIR/settled_bed.bin)");
  if (is_liggghts_dump(path)) return read_liggghts_bed(path, setup, s);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open the settled bed " + path.string());
  BinaryReader r(in, path.string());
  if (r.bytes_left() < 8 || r.value<std::uint32_t>() != bed_magic)
    throw Error(path.string() + ": not a grancal settled bed (nor a LIGGGHTS dump starting with 'ITEM: TIMESTEP')");
  if (const auto version = r.value<std::uint32_t>(); version != bed_version)
    throw Error(fmt::format("{}: bed format version {}, this grancal reads version {}; settle it again with --settle-only",
                            path.string(), version, bed_version));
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
  r.check_checksum();
  const std::size_t n = id.size();
  if (type.size() != n || rad.size() != n || x.size() != n || v.size() != n || w.size() != n)
    throw Error(fmt::format("{}: damaged bed: its arrays disagree ({} ids, {} types, {} radii, {} positions, {} velocities, "
                            "{} angular velocities)",
                            path.string(), n, type.size(), rad.size(), x.size(), v.size(), w.size()));
  State bed;
  for (std::size_t i = 0; i < n; ++i) {
    if (type[i] < 0 || type[i] >= static_cast<int>(setup.scene.materials.size()) || setup.scene.materials[type[i]].is_wall)
      throw Error(fmt::format("{}: particle {} has type {}, not a particle type of the case", path.string(), id[i], type[i]));
    if (!(rad[i] > 0.0) || !std::isfinite(rad[i]))
      throw Error(fmt::format("{}: particle {} has radius {}", path.string(), id[i], rad[i]));
    bed.particles.add_with_id(id[i], type[i], rad[i], setup.scene.materials[type[i]].density, x[i], v[i], w[i]);
  }
  check_bed(path.string(), setup, bed.particles);
  s = std::move(bed);
  s.particles_changed();
}

}  // namespace grancal::drum
