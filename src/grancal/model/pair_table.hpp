#pragma once
// Per type-pair constants of the contact law, computed once at setup (PHYSICS.md,
// "Effective properties"). Everything that depends only on the two materials and the pair
// coefficients lives here; what depends on the particles (R*, m*) is formed per contact.
#include <vector>

#include "grancal/model/material.hpp"

namespace grancal {

struct PairConstants {
  double y_star = 0.0;   // 1/Y* = (1-nu_i^2)/Y_i + (1-nu_j^2)/Y_j
  double g_star = 0.0;   // 1/G* = 2(2-nu_i)(1+nu_i)/Y_i + 2(2-nu_j)(1+nu_j)/Y_j
  double beta = 0.0;     // beta = ln(e) / sqrt(ln(e)^2 + pi^2)   (<= 0)
  // gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*) with S_n = 2 Y* sqrt(R* delta)
  //         = damp_n * sqrt(m* sqrt(R* delta)),   damp_n = -2 sqrt(5/6) beta sqrt(2 Y*)
  double damp_n = 0.0;
  // gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*) with S_t = 8 G* sqrt(R* delta)
  //         = damp_t * sqrt(m* sqrt(R* delta)),   damp_t = -2 sqrt(5/6) beta sqrt(8 G*)
  double damp_t = 0.0;
  double mu = 0.0;
  double mu_r = 0.0;
};

PairConstants make_pair_constants(const Material& a, const Material& b, const PairCoefficients& c);

// Symmetric table over all types (particles and walls).
class PairTable {
 public:
  PairTable() = default;
  explicit PairTable(int types) : types_(types), table_(static_cast<std::size_t>(types * types)) {}
  void set(int a, int b, const PairConstants& c) {
    table_[static_cast<std::size_t>(a * types_ + b)] = c;
    table_[static_cast<std::size_t>(b * types_ + a)] = c;
  }
  const PairConstants& operator()(int a, int b) const { return table_[static_cast<std::size_t>(a * types_ + b)]; }
  int types() const { return types_; }

 private:
  int types_ = 0;
  std::vector<PairConstants> table_;
};

}  // namespace grancal
