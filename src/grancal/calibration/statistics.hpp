#pragma once
// Special functions for the calibration statistics: the regularised incomplete beta function
// (for F-test p-values) and the standard normal density and distribution (for expected
// improvement).
namespace grancal::calibration {

// I_x(a, b) = B(x; a, b) / B(a, b) for a, b > 0 and 0 <= x <= 1, by the continued fraction
// of Abramowitz & Stegun 26.5.8 evaluated with the modified Lentz method. NaN outside the domain.
double regularized_incomplete_beta(double x, double a, double b);

double normal_pdf(double z);  // phi(z) = exp(-z^2/2) / sqrt(2 pi)
double normal_cdf(double z);  // Phi(z) = erfc(-z / sqrt 2) / 2

}  // namespace grancal::calibration
