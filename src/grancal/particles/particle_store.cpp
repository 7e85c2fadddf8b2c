#include "grancal/particles/particle_store.hpp"

#include <algorithm>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal {

ParticleId ParticleStore::add(int type_, double radius_, double density, const Vec3& position, const Vec3& velocity,
                              const Vec3& angular_velocity) {
  const ParticleId pid = next_id_;
  add_with_id(pid, type_, radius_, density, position, velocity, angular_velocity);
  return pid;
}

void ParticleStore::add_with_id(ParticleId pid, int type_, double radius_, double density, const Vec3& position,
                                const Vec3& velocity, const Vec3& angular_velocity) {
  require_positive("particle radius", radius_);
  require_positive("particle density", density);
  if (!isfinite(position) || !isfinite(velocity) || !isfinite(angular_velocity))
    throw ParameterError("particle " + std::to_string(pid), "position and velocities must be finite");
  const double m = density * 4.0 / 3.0 * pi * radius_ * radius_ * radius_;
  id.push_back(pid);
  type.push_back(type_);
  radius.push_back(radius_);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / (0.4 * m * radius_ * radius_));
  x.push_back(position);
  v.push_back(velocity);
  w.push_back(angular_velocity);
  f.push_back({});
  t.push_back({});
  next_id_ = std::max(next_id_, pid + 1);
}

void ParticleStore::reserve(int n) {
  const auto s = static_cast<std::size_t>(n);
  id.reserve(s); type.reserve(s); radius.reserve(s); mass.reserve(s); inv_mass.reserve(s); inv_inertia.reserve(s);
  x.reserve(s); v.reserve(s); w.reserve(s); f.reserve(s); t.reserve(s);
}

void ParticleStore::permute(const std::vector<int>& order) {
  std::vector<ParticleId> si; permute_array(id, order, si);
  std::vector<int> st; permute_array(type, order, st);
  std::vector<double> sd;
  permute_array(radius, order, sd); permute_array(mass, order, sd);
  permute_array(inv_mass, order, sd); permute_array(inv_inertia, order, sd);
  std::vector<Vec3> sv;
  permute_array(x, order, sv); permute_array(v, order, sv); permute_array(w, order, sv);
  permute_array(f, order, sv); permute_array(t, order, sv);
}

int ParticleStore::remove_flagged(const std::vector<std::uint8_t>& flag) {
  std::vector<int> keep;
  keep.reserve(id.size());
  for (int i = 0; i < size(); ++i)
    if (!flag[static_cast<std::size_t>(i)]) keep.push_back(i);
  const int removed = size() - static_cast<int>(keep.size());
  if (removed > 0) permute(keep);  // permute() with a shorter order keeps only those slots
  return removed;
}

}  // namespace grancal
