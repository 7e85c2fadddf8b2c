#pragma once
// Splitting slots [0, n) into contiguous parts of about equal work, from a prefix sum of the
// per-slot work (work[i] = the work of slots [0, i), size n + 1). The force evaluation and
// the integrator cut the same parts, so that each thread keeps its own particles' data in
// its core's cache (sim/forces.cpp estimates the work at each list build).
#include <algorithm>
#include <cstddef>
#include <span>
#include <utility>

namespace grancal {

// Slots [first, second) of part `part` of `parts`; equal counts if work does not hold n + 1
// entries.
inline std::pair<int, int> split_by_work(std::span<const double> work, int n, int part, int parts) {
  const auto cut = [&](int t) {
    if (t <= 0) return 0;
    if (t >= parts) return n;
    if (work.size() != static_cast<std::size_t>(n) + 1)
      return static_cast<int>(static_cast<long long>(n) * t / parts);
    const double target = work[static_cast<std::size_t>(n)] * t / parts;
    return static_cast<int>(std::lower_bound(work.begin(), work.end(), target) - work.begin());
  };
  return {cut(part), cut(part + 1)};
}

}  // namespace grancal
