#include "grancal/sim/checkpoint.hpp"

namespace grancal {
namespace {
constexpr std::uint32_t state_magic = 0x47435354;  // "GCST"
constexpr std::uint32_t state_version = 1;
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
  s = State{};
  s.time = in.value<double>();
  s.step = in.value<std::int64_t>();
  ParticleStore& p = s.particles;
  p.set_next_id(in.value<ParticleId>());
  p.id = in.vector<ParticleId>(); p.type = in.vector<int>(); p.radius = in.vector<double>(); p.mass = in.vector<double>();
  p.inv_mass = in.vector<double>(); p.inv_inertia = in.vector<double>();
  p.x = in.vector<Vec3>(); p.v = in.vector<Vec3>(); p.w = in.vector<Vec3>(); p.f = in.vector<Vec3>(); p.t = in.vector<Vec3>();
  s.pairs.offset = in.vector<int>(); s.pairs.partner = in.vector<int>();
  s.pairs.history = in.vector<PairHistory>(); s.pairs.touching = in.vector<std::uint8_t>();
  s.wall_history = in.vector<PairHistory>(); s.wall_touching = in.vector<std::uint8_t>();
  s.mesh_slots = in.vector<MeshContactSlot>(); s.mesh_contact_count = in.vector<std::uint8_t>();
  s.neighbor.x_at_build = in.vector<Vec3>();
  s.neighbor.dirty = in.value<bool>();
  s.neighbor.builds = in.value<std::int64_t>();
  s.neighbor.builds_since_sort = in.value<std::int64_t>();
  s.forces_valid = in.value<bool>();
  s.mesh_contact_overflow = in.value<std::int64_t>();
  s.wall_loads = in.vector<WallLoad>();
  const std::size_t n = p.id.size();
  if (p.x.size() != n || p.v.size() != n || p.type.size() != n || s.pairs.offset.size() != n + 1)
    throw Error(in.source() + ": inconsistent state arrays");
}

}  // namespace grancal
