#include "grancal/io/snapshot.hpp"

#include <cmath>
#include <fmt/format.h>
#include <string>

#include "grancal/core/error.hpp"

namespace grancal::io {

void Snapshot::reserve(std::size_t n, bool with_omega, bool with_force) {
  id.reserve(n);
  type.reserve(n);
  position.reserve(n);
  velocity.reserve(n);
  radius.reserve(n);
  if (with_omega) omega.reserve(n);
  if (with_force) force.reserve(n);
}

namespace {

void require_size(std::size_t actual, std::size_t expected, const char* name, const std::string& source,
                  bool may_be_empty) {
  if (actual == expected || (may_be_empty && actual == 0)) return;
  throw Error(fmt::format("{}: snapshot array '{}' has {} entries, expected {} (one per particle)", source, name,
                          actual, expected));
}

void require_finite(const std::vector<Vec3>& values, const char* name, const std::string& source) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!isfinite(values[i])) throw Error(fmt::format("{}: '{}' of particle {} is not finite", source, name, i));
  }
}

}  // namespace

void validate(const Snapshot& s, const std::string& source) {
  const std::size_t n = s.size();
  require_size(s.id.size(), n, "id", source, false);
  require_size(s.type.size(), n, "type", source, false);
  require_size(s.velocity.size(), n, "velocity", source, false);
  require_size(s.radius.size(), n, "radius", source, false);
  require_size(s.omega.size(), n, "angular_velocity", source, true);
  require_size(s.force.size(), n, "force", source, true);
  require_finite(s.position, "position", source);
  require_finite(s.velocity, "velocity", source);
  require_finite(s.omega, "angular_velocity", source);
  require_finite(s.force, "force", source);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(std::isfinite(s.radius[i]) && s.radius[i] > 0.0)) {
      throw Error(fmt::format("{}: radius of particle {} (id {}) is {}, expected a finite value > 0", source, i,
                              s.id[i], s.radius[i]));
    }
  }
}

double mean_radius(const Snapshot& s) {
  if (s.radius.empty()) throw Error("mean radius of an empty snapshot: it holds no particles");
  double sum = 0.0;
  for (double r : s.radius) sum += r;
  return sum / static_cast<double>(s.radius.size());
}

Snapshot subset(const Snapshot& s, const std::vector<std::uint8_t>& keep) {
  if (keep.size() != s.size())
    throw Error("snapshot subset: " + std::to_string(keep.size()) + " flags for " + std::to_string(s.size()) + " particles");
  Snapshot out;
  out.time = s.time;
  auto pick = [&](const auto& from, auto& to) {
    if (from.empty()) return;
    for (std::size_t i = 0; i < keep.size(); ++i)
      if (keep[i]) to.push_back(from[i]);
  };
  pick(s.id, out.id);
  pick(s.type, out.type);
  pick(s.position, out.position);
  pick(s.velocity, out.velocity);
  pick(s.omega, out.omega);
  pick(s.force, out.force);
  pick(s.radius, out.radius);
  return out;
}

}  // namespace grancal::io
