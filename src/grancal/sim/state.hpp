#pragma once
// Everything that changes during a run: time, particles, contact histories, neighbour lists,
// wall loads, counters. Functions of (Model, State) advance it; Model never changes.
#include <cstdint>
#include <vector>

#include "grancal/contact/history.hpp"
#include "grancal/neighbor/cell_grid.hpp"
#include "grancal/neighbor/pair_list.hpp"
#include "grancal/particles/particle_store.hpp"

namespace grancal {

// Force and torque on one wall, and its torque about its own axis through its centre/point.
struct WallLoad {
  Vec3 force;
  Vec3 torque;          // about the wall's reference point (centre of a cylinder, point of a plane)
  double axial_torque = 0.0;  // torque . axis: what the drive must supply is minus this
};

struct NeighborState {
  CellGrid grid;
  HistoryCarry carry;
  std::vector<Vec3> x_at_build;
  bool dirty = true;            // particles added or removed: rebuild before the next force call
  std::int64_t builds = 0;
  std::int64_t builds_since_sort = 0;
  double max_displacement2 = 0.0;
};

// Per-thread accumulation buffers of the force loop (thread 0 writes the particle arrays).
struct ThreadScratch {
  std::vector<Vec3> f, t;
  std::vector<WallLoad> walls;
};

struct State {
  double time = 0.0;
  std::int64_t step = 0;
  ParticleStore particles;
  PairList pairs;
  // Wall contact history, slot-major per particle: entry i * wall_slots + s.
  std::vector<PairHistory> wall_history;
  std::vector<std::uint8_t> wall_touching;
  std::vector<WallLoad> wall_loads;  // per wall: planes first, then cylinders
  NeighborState neighbor;
  std::vector<ThreadScratch> scratch;
  bool forces_valid = false;         // F and T belong to the current positions

  // Call after adding or removing particles by hand.
  void particles_changed() { neighbor.dirty = true; forces_valid = false; }
  int contact_count() const;         // particle-particle plus particle-wall contacts now
};

}  // namespace grancal
