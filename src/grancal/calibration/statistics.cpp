#include "grancal/calibration/statistics.hpp"

#include <cmath>

#include "grancal/core/constants.hpp"

namespace grancal::calibration {
namespace {

constexpr double tiny = 1e-300;
constexpr double epsilon = 1e-15;
constexpr int max_terms = 500;

// The continued fraction 1 / (1 + d1 / (1 + d2 / (1 + ...))) of A&S 26.5.8, with
// d_{2m+1} = -(a+m)(a+b+m) x / ((a+2m)(a+2m+1)) and d_{2m} = m(b-m) x / ((a+2m-1)(a+2m)).
double beta_continued_fraction(double x, double a, double b) {
  double f = tiny, c = tiny, d = 0.0;
  for (int j = 1; j <= max_terms; ++j) {
    double numerator = 1.0;  // a_1 = 1, a_{j+1} = d_j
    if (j > 1) {
      const int k = j - 1;  // index of d_k
      const double m = static_cast<double>(k / 2);
      numerator = (k % 2 == 1) ? -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))
                               : m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m));
    }
    d = 1.0 + numerator * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + numerator / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = c * d;  // modified Lentz: f_j = f_{j-1} c_j d_j
    f *= delta;
    if (std::fabs(delta - 1.0) < epsilon) break;
  }
  return f;  // f started at `tiny` for b0 = 0; the first step's c = 1 + 1/tiny brings it to a1/b1 = 1
}

}  // namespace

double regularized_incomplete_beta(double x, double a, double b) {
  if (!(a > 0) || !(b > 0) || !(x >= 0) || !(x <= 1)) return NAN;
  if (x == 0.0 || x == 1.0) return x;
  // Converges fast for x < (a+1)/(a+b+2); otherwise use I_x(a,b) = 1 - I_{1-x}(b,a).
  if (x > (a + 1.0) / (a + b + 2.0)) return 1.0 - regularized_incomplete_beta(1.0 - x, b, a);
  const double log_front = a * std::log(x) + b * std::log1p(-x) + std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  return std::exp(log_front) * beta_continued_fraction(x, a, b) / a;
}

double normal_pdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * pi); }

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

}  // namespace grancal::calibration
