#pragma once
// The compiled scene: immutable once built. Materials, type-pair constants, contact law,
// gravity, timestep, neighbour settings and walls. Particles and their motion are State
// (sim/state.hpp), never Model.
#include <string>
#include <vector>

#include "grancal/core/vec3.hpp"
#include "grancal/model/contact_law.hpp"
#include "grancal/model/material.hpp"
#include "grancal/model/pair_table.hpp"
#include "grancal/model/walls.hpp"

namespace grancal {

struct NeighborSettings {
  double skin = 0.0;     // Verlet skin [m]; 0 = choose 0.1 * smallest radius... set by builder
  int sort_every = 1;    // spatially re-sort the particle arrays every n-th rebuild (0 = never)
  bool rebuild_every_step = false;  // for verification: ignore the skin rule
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

  int type_count() const { return static_cast<int>(materials.size()); }
  // Number of per-particle wall history slots: one per plane, three per cylinder.
  int wall_slots() const { return static_cast<int>(planes.size()) + cylinder_slots * static_cast<int>(cylinders.size()); }
  bool has_pair(int a, int b) const { return pair_defined[static_cast<std::size_t>(a)][static_cast<std::size_t>(b)]; }
};

// Validates every parameter (ParameterError naming it) and precomputes the pair table.
// Every pair between particle types, and between particle types and each wall's type, must be
// defined.
Model compile_model(const SceneSpec& spec);

}  // namespace grancal
