#pragma once
// Structure-of-arrays particle storage. Each per-particle quantity is its own contiguous
// array (vectors as arrays of Vec3, like LAMMPS's x[i][3]); a particle's stable id survives
// insertion, removal and spatial re-sorting, while its index does not.
#include <cstdint>
#include <vector>

#include "grancal/core/vec3.hpp"

namespace grancal {

using ParticleId = std::int64_t;

class ParticleStore {
 public:
  // Arrays, index = current slot. Public for the hot loops; keep them the same length.
  std::vector<ParticleId> id;
  std::vector<int> type;
  std::vector<double> radius;
  std::vector<double> mass;
  std::vector<double> inv_mass;
  std::vector<double> inv_inertia;  // I = (2/5) m R^2
  std::vector<Vec3> x;              // position
  std::vector<Vec3> v;              // velocity
  std::vector<Vec3> w;              // angular velocity
  std::vector<Vec3> f;              // force (gravity included)
  std::vector<Vec3> t;              // torque

  int size() const { return static_cast<int>(id.size()); }
  bool empty() const { return id.empty(); }

  // Adds a sphere of the given density; returns its new stable id.
  ParticleId add(int type, double radius, double density, const Vec3& position, const Vec3& velocity = {},
                 const Vec3& angular_velocity = {});
  // Adds with an explicit id (checkpoints); ids must stay unique.
  void add_with_id(ParticleId id, int type, double radius, double density, const Vec3& position, const Vec3& velocity,
                   const Vec3& angular_velocity);

  // Reorders every array so that new slot k holds old slot order[k].
  void permute(const std::vector<int>& order);
  // Removes the particles whose flag is set, keeping the others' order. Returns how many.
  int remove_flagged(const std::vector<std::uint8_t>& flag);

  ParticleId next_id() const { return next_id_; }
  void set_next_id(ParticleId n) { next_id_ = n; }
  void reserve(int n);

 private:
  ParticleId next_id_ = 0;
};

// Applies `order` (new slot k holds old slot order[k]) to any per-particle array.
template <typename T>
void permute_array(std::vector<T>& a, const std::vector<int>& order, std::vector<T>& scratch) {
  scratch.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = a[static_cast<std::size_t>(order[k])];
  a.swap(scratch);
}

}  // namespace grancal
