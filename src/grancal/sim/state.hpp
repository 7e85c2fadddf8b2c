#pragma once
// Everything that changes during a run: time, particles, contact histories, neighbour lists,
// wall loads, counters. Functions of (Model, State) advance it; Model never changes.
#include <cstdint>
#include <memory>
#include <vector>

#include "grancal/contact/hertz_mindlin_batch.hpp"
#include "grancal/contact/history.hpp"
#include "grancal/model/model.hpp"
#include "grancal/mesh/mesh_query.hpp"
#include "grancal/mesh/transform.hpp"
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
  // Particles within reach of a plane or cylinder wall (closer than R_i + skin at the last
  // build; the walls' surfaces do not move), in slot order, and the model they were found for.
  std::vector<int> wall_candidates;
  std::int64_t wall_candidates_build = -1;  // the value of `builds` they were found at
  std::vector<PlaneWall> wall_candidates_planes;       // the walls they were found for
  std::vector<CylinderWall> wall_candidates_cylinders;
  double wall_candidates_skin = -1.0;
  // Estimated work per slot as a prefix sum, for the threads' ranges (sim/forces.cpp),
  // estimated at the build `work_build`.
  std::vector<double> work;
  std::int64_t work_build = -1;
  // The particles' type when they all have one (most beds), found at each build; -1 if not.
  // Their pairs then share one set of constants, which the force loop need not gather.
  int single_type = -1;
  // The particles' radius and mass when they all have one of each (a monodisperse bed), found
  // at each build; -1 if not. The force loop's contact distance is then one constant, and it
  // need not gather the radii and masses.
  double uniform_radius = -1.0, uniform_mass = -1.0;
};

// A particle's contact with a mesh wall. Mesh contacts are matched from step to step by
// mesh and normal direction, so the history survives the contact point moving onto a
// neighbouring triangle.
struct MeshContactSlot {
  Vec3 normal;        // world frame, from the wall to the particle, at the last evaluation
  PairHistory history;
  int mesh = -1;
};

// A particle's clearance from every mesh wall, found at time `time` at position x: while its
// displacement since plus the walls' largest sweep since (MeshWall::max_wall_speed times the
// time) stays below gap, it cannot touch a mesh, and the mesh queries are skipped. gap <= 0:
// unknown (query this step). A cache only: results are the same without it.
struct MeshClearance {
  Vec3 x;
  double time = 0.0;
  double gap = -1.0;
};

// A force and torque that a thread owes to a particle outside its own range of slots,
// applied by the owning thread after the pair loop.
struct GhostLoad {
  int j;
  Vec3 f, t;
};

// A particle-wall contact queued in a thread's wall batch: whose it is, where its history
// lives, and what the wall's load needs (the contact point, the wall's reference point and
// axis).
struct WallLane {
  int i = 0;
  int wall = 0;
  PairHistory* history = nullptr;
  Vec3 contact, ref, axis;
};

// Per-thread work space of the force loop. A thread writes the forces of its own range of
// particles directly and queues what it owes to other ranges as ghost loads.
struct ThreadScratch {
  // work space only, nothing that outlives an evaluation: a copied State gets fresh scratch
  ThreadScratch() = default;
  ThreadScratch(const ThreadScratch&) : ThreadScratch() {}
  ThreadScratch& operator=(const ThreadScratch&) { return *this; }
  ThreadScratch(ThreadScratch&&) = default;
  ThreadScratch& operator=(ThreadScratch&&) = default;
  std::unique_ptr<contact::PairBatch> batch = std::make_unique<contact::PairBatch>();
  int batch_k[contact::batch_capacity], batch_i[contact::batch_capacity];
  // the pair constants that fill every lane of `batch` when all particles share one type
  // (sim/forces.cpp); not valid after a batch of mixed types
  PairConstants batch_constants;
  bool batch_constants_valid = false;
  // likewise the radius and mass that fill every lane's radii and masses in a monodisperse bed
  double batch_radius = 0, batch_mass = 0;
  bool batch_sizes_valid = false;
  // contacts with the plane and cylinder walls, queued for the batched law
  std::unique_ptr<contact::PairBatch> wall_batch = std::make_unique<contact::PairBatch>();
  WallLane wall_lanes[contact::batch_capacity];
  int wall_count = 0;
  std::vector<GhostLoad> ghosts;
  std::vector<WallLoad> walls;
  mesh::ContactBuffer mesh_contacts;
  MeshContactSlot matched[max_mesh_contacts];
};

// Where a mesh wall is at the current time (computed once per force evaluation).
struct MeshPose {
  mesh::RigidTransform body_to_world;
  Vec3 omega;       // angular velocity vector
  Vec3 axis_point;  // a point on the rotation axis, world frame
  Vec3 axis;        // unit rotation axis (for the axial torque)
};

struct State {
  double time = 0.0;
  std::int64_t step = 0;
  ParticleStore particles;
  PairList pairs;
  // Wall contact history, slot-major per particle: entry i * wall_slots + s.
  std::vector<PairHistory> wall_history;
  std::vector<std::uint8_t> wall_touching;
  // Mesh contacts, max_mesh_contacts slots per particle: entry i * max_mesh_contacts + k,
  // the first mesh_contact_count[i] of them in use.
  std::vector<MeshContactSlot> mesh_slots;
  std::vector<std::uint8_t> mesh_contact_count;
  std::vector<MeshClearance> mesh_clearance;  // per particle (sim/forces.cpp)
  std::vector<const void*> mesh_clearance_key;  // the mesh walls (query, motion) it was found for
  std::vector<MeshPose> mesh_poses;
  std::int64_t mesh_contact_overflow = 0;  // contacts dropped because a particle had too many
  std::vector<WallLoad> wall_loads;  // per wall: planes, then cylinders, then meshes
  NeighborState neighbor;
  std::vector<ThreadScratch> scratch;
  bool forces_valid = false;         // F and T belong to the current positions

  // Call after adding or removing particles by hand.
  void particles_changed() { neighbor.dirty = true; forces_valid = false; }
  int contact_count() const;         // particle-particle plus particle-wall contacts now
};

}  // namespace grancal
