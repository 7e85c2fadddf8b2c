#pragma once
// Designs of experiments for friction calibration: the full factorial the seed thesis used
// (Table 4: 5 levels of rolling x 5 levels of static friction = 25 runs per drum speed) and
// a seeded Latin hypercube for space-filling designs over continuous ranges.
#include <cstdint>
#include <string>
#include <vector>

namespace grancal::calibration {

// One factor of a design: `levels` for a full factorial, [lo, hi] for a Latin hypercube.
struct Factor {
  std::string key;
  std::vector<double> levels;
  double lo = 0, hi = 0;
};

// One run of a design; values[i] is the setting of factor i. Run numbers start at 1.
struct DesignPoint {
  int run = 0;
  std::vector<double> values;
};

// Full factorial; the FIRST factor varies slowest (thesis Table 4: rolling slowest, static
// fastest: run 1 = (0,0), run 2 = (0,0.25), ..., run 6 = (0.25,0), ..., run 25 = (1,1)).
// Throws ParameterError for no factors or a factor without levels.
std::vector<DesignPoint> full_factorial(const std::vector<Factor>& factors);

// Latin hypercube in [lo, hi] per factor, n points, seeded: each factor's range is cut into
// n equal strata and every stratum holds exactly one point. Of several random candidate
// designs the one with the largest minimum pairwise distance (in the unit cube) is kept
// (maximin). Throws ParameterError for n < 1, no factors, or lo >= hi.
std::vector<DesignPoint> latin_hypercube(const std::vector<Factor>& factors, int n, std::uint64_t seed);

// Smallest pairwise Euclidean distance of the points mapped to the unit cube by each
// factor's [lo, hi]; +infinity for fewer than two points. Used for the maximin choice.
double min_pairwise_distance(const std::vector<DesignPoint>& points, const std::vector<Factor>& factors);

}  // namespace grancal::calibration
