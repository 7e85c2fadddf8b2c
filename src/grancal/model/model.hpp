#pragma once
// The compiled scene: immutable once built. Materials, type-pair constants, contact law,
// gravity, timestep, neighbour settings and walls. Particles and their motion are State
// (sim/state.hpp), never Model.
#include <memory>
#include <string>
#include <vector>

#include "grancal/core/vec3.hpp"
#include "grancal/model/contact_law.hpp"
#include "grancal/model/material.hpp"
#include "grancal/model/pair_table.hpp"
#include "grancal/model/walls.hpp"

namespace grancal::mesh {
class MeshQuery;
struct MeshMotion;
}

namespace grancal {

// A triangle-mesh wall: the geometry in its body frame (pose at t = 0) with its broadphase,
// and its prescribed motion. Particles are mapped into the body frame to be tested.
struct MeshWall {
  std::string name;
  std::shared_ptr<const mesh::MeshQuery> query;
  std::shared_ptr<const mesh::MeshMotion> motion;
  int type = 0;
  // Set by compile_model: the largest speed of any point of the mesh, max(|omega|,
  // |omega_from|) times the farthest vertex's distance from the axis plus |v| (the clearance
  // test of sim/forces.cpp).
  double max_wall_speed = 0.0;
};

// Per particle, at most this many mesh contacts at once (all meshes together).
inline constexpr int max_mesh_contacts = 6;

struct NeighborSettings {
  double skin = 0.0;     // Verlet skin [m]; 0 = the list is rebuilt whenever any particle moves
  int sort_every = 1;    // spatially re-sort the particle arrays every n-th rebuild (0 = never)
  bool rebuild_every_step = false;  // for verification: ignore the skin rule
  bool mesh_clearance = true;       // skip mesh queries for particles that cannot reach a mesh (false: verification)
};

// Plain description of a scene, validated and compiled by compile_model().
struct SceneSpec {
  std::vector<Material> materials;  // index = type id; walls are materials with is_wall
  struct Pair {
    int a = 0, b = 0;
    PairCoefficients coefficients;
  };
  std::vector<Pair> pairs;
  ContactLaw law;
  Vec3 gravity{0.0, 0.0, -9.81};
  double dt = 0.0;
  NeighborSettings neighbor;
  std::vector<PlaneWall> planes;
  std::vector<CylinderWall> cylinders;
  std::vector<MeshWall> meshes;
};

struct Model {
  std::vector<Material> materials;
  PairTable pairs;
  std::vector<std::vector<bool>> pair_defined;
  ContactLaw law;
  Vec3 gravity;
  double dt = 0.0;
  NeighborSettings neighbor;
  std::vector<PlaneWall> planes;
  std::vector<CylinderWall> cylinders;
  std::vector<MeshWall> meshes;

  int type_count() const { return static_cast<int>(materials.size()); }
  // Number of per-particle wall history slots: one per plane, three per cylinder.
  int wall_slots() const { return static_cast<int>(planes.size()) + cylinder_slots * static_cast<int>(cylinders.size()); }
  // Walls with a load entry: planes, then cylinders, then meshes.
  int wall_count() const { return static_cast<int>(planes.size() + cylinders.size() + meshes.size()); }
  bool has_pair(int a, int b) const { return pair_defined[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)]; }
};

// Validates every parameter (ParameterError naming it) and precomputes the pair table.
// Every pair between particle types, and between particle types and each wall's type, must be
// defined.
Model compile_model(const SceneSpec& spec);

}  // namespace grancal
