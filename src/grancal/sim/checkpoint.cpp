#include "grancal/sim/checkpoint.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace grancal {
namespace {
constexpr std::uint32_t state_magic = 0x47435354;  // "GCST"
constexpr std::uint32_t state_version = 1;

[[noreturn]] void damaged(const std::string& source, const std::string& what) {
  throw Error(source + ": damaged state: " + what);
}

template <typename T>
void require_size(const std::string& source, const std::vector<T>& v, std::size_t n, const char* name) {
  if (v.size() != n) damaged(source, fmt::format("{} holds {} entries, expected {}", name, v.size(), n));
}

// Every index the engine follows without checking is checked here: array lengths agree,
// the pair list's rows and partners lie inside the particle arrays, mesh contact counts fit
// their slots; radii and masses are positive and positions finite.
void check_structure(const std::string& src, const State& s) {
  const ParticleStore& p = s.particles;
  const std::size_t n = p.id.size();
  require_size(src, p.type, n, "type"); require_size(src, p.radius, n, "radius"); require_size(src, p.mass, n, "mass");
  require_size(src, p.inv_mass, n, "inv_mass"); require_size(src, p.inv_inertia, n, "inv_inertia");
  require_size(src, p.x, n, "x"); require_size(src, p.v, n, "v"); require_size(src, p.w, n, "w");
  require_size(src, p.f, n, "f"); require_size(src, p.t, n, "t");
  if (n > static_cast<std::size_t>(std::numeric_limits<int>::max() / 2)) damaged(src, fmt::format("{} particles", n));
  if (!std::isfinite(s.time) || s.step < 0) damaged(src, fmt::format("time {} s at step {}", s.time, s.step));
  for (std::size_t i = 0; i < n; ++i) {
    if (p.type[i] < 0) damaged(src, fmt::format("particle {} has type {}", i, p.type[i]));
    if (!(p.radius[i] > 0.0) || !std::isfinite(p.radius[i]) || !(p.mass[i] > 0.0) || !std::isfinite(p.mass[i]))
      damaged(src, fmt::format("particle {} has radius {} m and mass {} kg", i, p.radius[i], p.mass[i]));
    if (!isfinite(p.x[i])) damaged(src, fmt::format("particle {} has a non-finite position", i));
  }
  const PairList& pl = s.pairs;
  require_size(src, pl.offset, n + 1, "pair list offsets");
  if (pl.offset[0] != 0) damaged(src, "the pair list does not start at 0");
  for (std::size_t i = 0; i < n; ++i)
    if (pl.offset[i + 1] < pl.offset[i]) damaged(src, fmt::format("pair list row {} has negative length", i));
  const std::size_t entries = pl.partner.size();
  if (static_cast<std::size_t>(pl.offset[n]) != entries)
    damaged(src, fmt::format("the pair list's rows end at {}, but it holds {} partners", pl.offset[n], entries));
  require_size(src, pl.history, entries, "pair histories");
  require_size(src, pl.touching, entries, "pair touching flags");
  for (std::size_t k = 0; k < entries; ++k)
    if (pl.partner[k] < 0 || static_cast<std::size_t>(pl.partner[k]) >= n)
      damaged(src, fmt::format("pair {} names particle {} of {}", k, pl.partner[k], n));
  require_size(src, s.wall_touching, s.wall_history.size(), "wall touching flags");
  require_size(src, s.mesh_slots, s.mesh_contact_count.size() * max_mesh_contacts, "mesh contact slots");
  for (std::size_t i = 0; i < s.mesh_contact_count.size(); ++i)
    if (s.mesh_contact_count[i] > max_mesh_contacts)
      damaged(src, fmt::format("particle {} has {} mesh contacts (at most {})", i, s.mesh_contact_count[i], max_mesh_contacts));
  if (!s.neighbor.dirty) require_size(src, s.neighbor.x_at_build, n, "neighbour-list positions");
  if (s.neighbor.builds < 0 || s.neighbor.builds_since_sort < 0 || s.mesh_contact_overflow < 0)
    damaged(src, "negative counters");
}

}  // namespace

void write_state(BinaryWriter& out, const State& s) {
  out.value(state_magic);
  out.value(state_version);
  out.value(s.time);
  out.value(s.step);
  const ParticleStore& p = s.particles;
  out.value(p.next_id());
  out.vector(p.id); out.vector(p.type); out.vector(p.radius); out.vector(p.mass);
  out.vector(p.inv_mass); out.vector(p.inv_inertia);
  out.vector(p.x); out.vector(p.v); out.vector(p.w); out.vector(p.f); out.vector(p.t);
  out.vector(s.pairs.offset); out.vector(s.pairs.partner); out.vector(s.pairs.history); out.vector(s.pairs.touching);
  out.vector(s.wall_history); out.vector(s.wall_touching);
  out.vector(s.mesh_slots); out.vector(s.mesh_contact_count);
  out.vector(s.neighbor.x_at_build);
  out.value(s.neighbor.dirty);
  out.value(s.neighbor.builds);
  out.value(s.neighbor.builds_since_sort);
  out.value(s.forces_valid);
  out.value(s.mesh_contact_overflow);
  out.vector(s.wall_loads);
}

void read_state(BinaryReader& in, State& s) {
  if (in.value<std::uint32_t>() != state_magic) throw Error(in.source() + ": not a grancal state");
  if (in.value<std::uint32_t>() != state_version) throw Error(in.source() + ": state written by another grancal version");
  State r;
  r.time = in.value<double>();
  r.step = in.value<std::int64_t>();
  ParticleStore& p = r.particles;
  p.set_next_id(in.value<ParticleId>());
  p.id = in.vector<ParticleId>(); p.type = in.vector<int>(); p.radius = in.vector<double>(); p.mass = in.vector<double>();
  p.inv_mass = in.vector<double>(); p.inv_inertia = in.vector<double>();
  p.x = in.vector<Vec3>(); p.v = in.vector<Vec3>(); p.w = in.vector<Vec3>(); p.f = in.vector<Vec3>(); p.t = in.vector<Vec3>();
  r.pairs.offset = in.vector<int>(); r.pairs.partner = in.vector<int>();
  r.pairs.history = in.vector<PairHistory>(); r.pairs.touching = in.vector<std::uint8_t>();
  r.wall_history = in.vector<PairHistory>(); r.wall_touching = in.vector<std::uint8_t>();
  r.mesh_slots = in.vector<MeshContactSlot>(); r.mesh_contact_count = in.vector<std::uint8_t>();
  r.neighbor.x_at_build = in.vector<Vec3>();
  // bools are read as bytes: any other value than 0 or 1 is undefined behaviour as a bool
  const auto flag = [&](const char* name) {
    const auto b = in.value<std::uint8_t>();
    if (b > 1) damaged(in.source(), fmt::format("flag {} = {}", name, b));
    return b == 1;
  };
  r.neighbor.dirty = flag("dirty");
  r.neighbor.builds = in.value<std::int64_t>();
  r.neighbor.builds_since_sort = in.value<std::int64_t>();
  r.forces_valid = flag("forces_valid");
  r.mesh_contact_overflow = in.value<std::int64_t>();
  r.wall_loads = in.vector<WallLoad>();
  check_structure(in.source(), r);
  s = std::move(r);
}

void check_state(const Model& model, const State& s, const std::string& source) {
  const ParticleStore& p = s.particles;
  const std::size_t n = p.id.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int t = p.type[i];
    if (t < 0 || t >= model.type_count() || model.materials[static_cast<std::size_t>(t)].is_wall)
      damaged(source, fmt::format("particle {} has type {}, not a particle type of the case", i, t));
  }
  if (!s.neighbor.dirty) {
    require_size(source, s.wall_history, n * static_cast<std::size_t>(model.wall_slots()), "wall histories");
    if (!model.meshes.empty()) require_size(source, s.mesh_contact_count, n, "mesh contact counts");
  }
  for (std::size_t i = 0; i < s.mesh_contact_count.size(); ++i)
    for (int k = 0; k < s.mesh_contact_count[i]; ++k) {
      const int m = s.mesh_slots[i * max_mesh_contacts + static_cast<std::size_t>(k)].mesh;
      if (m < 0 || m >= static_cast<int>(model.meshes.size()))
        damaged(source, fmt::format("particle {} touches mesh {}, the case has {}", i, m, model.meshes.size()));
    }
  if (!s.wall_loads.empty()) require_size(source, s.wall_loads, static_cast<std::size_t>(model.wall_count()), "wall loads");
}

}  // namespace grancal
