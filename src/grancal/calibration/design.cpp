#include "grancal/calibration/design.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "grancal/core/error.hpp"
#include "grancal/core/random.hpp"

namespace grancal::calibration {
namespace {

constexpr int maximin_candidates = 20;

void require_factors(const std::vector<Factor>& factors) {
  if (factors.empty()) throw ParameterError("factors", "a design needs at least one factor");
}

void require_range(const Factor& f) {
  if (!std::isfinite(f.lo) || !std::isfinite(f.hi) || !(f.lo < f.hi))
    throw ParameterError("factor '" + f.key + "'", fmt::format("needs finite bounds with lo < hi (got [{}, {}])", f.lo, f.hi));
}

// One random Latin hypercube: for each factor a random permutation of the n strata, and a
// uniform position inside each stratum.
std::vector<DesignPoint> random_hypercube(const std::vector<Factor>& factors, int n, Random& rng) {
  std::vector<DesignPoint> points(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    points[static_cast<std::size_t>(i)].run = i + 1;
    points[static_cast<std::size_t>(i)].values.resize(factors.size());
  }
  std::vector<int> strata(static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < factors.size(); ++k) {
    std::iota(strata.begin(), strata.end(), 0);
    std::shuffle(strata.begin(), strata.end(), rng.engine());
    const double width = (factors[k].hi - factors[k].lo) / n;
    for (std::size_t i = 0; i < points.size(); ++i)
      points[i].values[k] = factors[k].lo + (strata[i] + rng.uniform()) * width;
  }
  return points;
}

}  // namespace

std::vector<DesignPoint> full_factorial(const std::vector<Factor>& factors) {
  require_factors(factors);
  std::size_t total = 1;
  for (const Factor& f : factors) {
    if (f.levels.empty()) throw ParameterError("factor '" + f.key + "'", "a full factorial needs at least one level");
    total *= f.levels.size();
  }
  std::vector<DesignPoint> points(total);
  for (std::size_t index = 0; index < total; ++index) {
    DesignPoint& p = points[index];
    p.run = static_cast<int>(index) + 1;
    p.values.resize(factors.size());
    // Mixed-radix digits of index, the last factor being the fastest digit.
    std::size_t rest = index;
    for (std::size_t k = factors.size(); k-- > 0;) {
      const std::size_t m = factors[k].levels.size();
      p.values[k] = factors[k].levels[rest % m];
      rest /= m;
    }
  }
  return points;
}

double min_pairwise_distance(const std::vector<DesignPoint>& points, const std::vector<Factor>& factors) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      double d2 = 0;
      for (std::size_t k = 0; k < factors.size(); ++k) {
        const double d = (points[i].values[k] - points[j].values[k]) / (factors[k].hi - factors[k].lo);
        d2 += d * d;
      }
      best = std::min(best, std::sqrt(d2));
    }
  }
  return best;
}

std::vector<DesignPoint> latin_hypercube(const std::vector<Factor>& factors, int n, std::uint64_t seed) {
  require_factors(factors);
  if (n < 1) throw ParameterError("n", n, "at least 1 point");
  for (const Factor& f : factors) require_range(f);
  Random rng(seed);
  std::vector<DesignPoint> best = random_hypercube(factors, n, rng);
  double best_distance = min_pairwise_distance(best, factors);
  for (int c = 1; c < maximin_candidates; ++c) {
    std::vector<DesignPoint> candidate = random_hypercube(factors, n, rng);
    const double d = min_pairwise_distance(candidate, factors);
    if (d > best_distance) {
      best = std::move(candidate);
      best_distance = d;
    }
  }
  return best;
}

}  // namespace grancal::calibration
