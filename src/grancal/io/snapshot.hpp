#pragma once
// One moment of a particle simulation, as handed from the engine (or read from a file) to
// the measurement code. Structure of arrays, SI units. `omega` and `force` may be empty
// when unknown (e.g. a LIGGGHTS dump without those columns); every other array has size().
#include <cstdint>
#include <string>
#include <vector>

#include "grancal/core/vec3.hpp"

namespace grancal::io {

struct Snapshot {
  double time = 0;  // s
  std::vector<std::int64_t> id;
  std::vector<int> type;
  std::vector<Vec3> position;  // m
  std::vector<Vec3> velocity;  // m/s
  std::vector<Vec3> omega;     // rad/s, empty when unknown
  std::vector<Vec3> force;     // N, empty when unknown
  std::vector<double> radius;  // m

  std::size_t size() const { return position.size(); }
  bool empty() const { return position.empty(); }
  bool has_omega() const { return !omega.empty(); }
  bool has_force() const { return !force.empty(); }

  // Reserves every array (omega and force only when wanted).
  void reserve(std::size_t n, bool with_omega, bool with_force);
};

// Throws grancal::Error naming `source` and the first inconsistency: array sizes that
// differ from position.size(), a non-finite value, or a radius that is not > 0.
void validate(const Snapshot& snapshot, const std::string& source);

// Mean particle radius; throws grancal::Error for an empty snapshot.
double mean_radius(const Snapshot& snapshot);

// The particles i with keep[i] != 0, every array kept in step (keep.size() == size()).
Snapshot subset(const Snapshot& snapshot, const std::vector<std::uint8_t>& keep);

}  // namespace grancal::io
