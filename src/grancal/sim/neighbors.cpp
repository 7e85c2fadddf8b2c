// Neighbour-list maintenance: the skin rule, spatial re-sorting and history carry-over.
#include <algorithm>
#include <numeric>

#include "grancal/sim/step.hpp"

namespace grancal {
namespace {

double max_radius(const ParticleStore& p) {
  double r = 0.0;
  for (double ri : p.radius) r = std::max(r, ri);
  return r;
}

// Reorders every per-particle array of the state; new slot k holds old slot order[k].
void permute_state(const Model& model, State& s, const std::vector<int>& order) {
  const auto old_n = static_cast<std::size_t>(s.particles.size());
  s.particles.permute(order);
  if (!model.meshes.empty()) {
    std::vector<MeshContactSlot> ms(order.size() * max_mesh_contacts);
    std::vector<std::uint8_t> mc(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      const auto from = static_cast<std::size_t>(order[k]);
      mc[k] = s.mesh_contact_count[from];
      for (int q = 0; q < max_mesh_contacts; ++q) ms[k * max_mesh_contacts + q] = s.mesh_slots[from * max_mesh_contacts + q];
    }
    s.mesh_slots.swap(ms);
    s.mesh_contact_count.swap(mc);
    if (s.mesh_clearance.size() == old_n) {
      std::vector<MeshClearance> cl(order.size());
      for (std::size_t k = 0; k < order.size(); ++k) cl[k] = s.mesh_clearance[static_cast<std::size_t>(order[k])];
      s.mesh_clearance.swap(cl);
    } else {
      s.mesh_clearance.assign(order.size(), MeshClearance{});
    }
  }
  const int slots = model.wall_slots();
  if (slots == 0) return;
  std::vector<PairHistory> h(order.size() * static_cast<std::size_t>(slots));
  std::vector<std::uint8_t> t(h.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    for (int q = 0; q < slots; ++q) {
      const std::size_t from = static_cast<std::size_t>(order[k]) * slots + q, to = k * slots + q;
      h[to] = s.wall_history[from];
      t[to] = s.wall_touching[from];
    }
  s.wall_history.swap(h);
  s.wall_touching.swap(t);
}

}  // namespace

namespace {

// Rebuilds the list after the arrays were reordered by old_slot (new slot k = old slot
// old_slot[k]; empty = unchanged), carrying the collected histories over.
void relist(const Model& model, State& s, const std::vector<int>& old_slot, double cell, long max_cells) {
  ParticleStore& p = s.particles;
  NeighborState& nb = s.neighbor;
  nb.grid.setup(p.x, cell, max_cells);
  nb.grid.bin(p.x);
  build_pair_list(p, nb.grid, model.neighbor.skin, nb.carry, old_slot, s.pairs);
  nb.x_at_build = p.x;
  nb.single_type = p.empty() ? -1 : p.type[0];
  for (int t : p.type)
    if (t != nb.single_type) { nb.single_type = -1; break; }
  nb.uniform_radius = p.empty() ? -1.0 : p.radius[0];
  nb.uniform_mass = p.empty() ? -1.0 : p.mass[0];
  for (int i = 0; i < p.size() && nb.uniform_radius > 0.0; ++i)
    if (p.radius[i] != nb.uniform_radius || p.mass[i] != nb.uniform_mass) nb.uniform_radius = nb.uniform_mass = -1.0;
  nb.max_displacement2 = 0.0;
  nb.dirty = false;
  ++nb.builds;
}

}  // namespace

void remove_particles(const Model& model, State& s, const std::vector<std::uint8_t>& remove) {
  ParticleStore& p = s.particles;
  if (s.neighbor.dirty) rebuild_neighbors(model, s);  // the list must describe the current arrays
  s.neighbor.carry.collect(s.pairs, p.id);
  std::vector<int> keep;
  keep.reserve(static_cast<std::size_t>(p.size()));
  for (int i = 0; i < p.size(); ++i)
    if (!remove[static_cast<std::size_t>(i)]) keep.push_back(i);
  if (static_cast<int>(keep.size()) == p.size()) return;
  permute_state(model, s, keep);
  relist(model, s, keep, 2.0 * max_radius(p) + model.neighbor.skin, 8L * p.size() + 1000L);
  s.forces_valid = false;
}

void rebuild_neighbors(const Model& model, State& s) {
  ParticleStore& p = s.particles;
  NeighborState& nb = s.neighbor;
  const int n = p.size();
  const auto slots = static_cast<std::size_t>(model.wall_slots());
  s.wall_history.resize(static_cast<std::size_t>(n) * slots);  // particles added since: no wall history yet
  s.wall_touching.resize(s.wall_history.size(), 0);
  if (!model.meshes.empty()) {
    s.mesh_slots.resize(static_cast<std::size_t>(n) * max_mesh_contacts);
    s.mesh_contact_count.resize(static_cast<std::size_t>(n), 0);
  }

  // 1. Remember the histories of the touching pairs, by the owner's current slot.
  nb.carry.collect(s.pairs, p.id);

  // 2. Spatial re-sort (particles of one cell contiguous) when due.
  const double skin = model.neighbor.skin;
  const double cell = 2.0 * max_radius(p) + skin;
  const long max_cells = 8L * n + 1000L;
  std::vector<int> old_slot;
  const bool sort = model.neighbor.sort_every > 0 && nb.builds_since_sort + 1 >= model.neighbor.sort_every;
  if (sort && n > 0) {
    nb.grid.setup(p.x, cell, max_cells);
    nb.grid.bin(p.x);
    old_slot = nb.grid.order();
    permute_state(model, s, old_slot);
    nb.builds_since_sort = 0;
  } else {
    ++nb.builds_since_sort;
  }

  // 3. Bin in the current order and build the list, carrying histories over.
  relist(model, s, old_slot, cell, max_cells);
}

}  // namespace grancal
