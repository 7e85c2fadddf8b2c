#include "grancal/core/error.hpp"

#include <cmath>
#include <fmt/format.h>

namespace grancal {

std::string SourceLocation::str() const {
  std::string s = file.empty() ? std::string("<command line>") : file;
  if (line > 0) s += fmt::format(":{}", line);
  if (column > 0) s += fmt::format(":{}", column);
  return s;
}

InputError::InputError(SourceLocation where, const std::string& what)
    : Error(where.str() + ": " + what), where_(std::move(where)) {}

ParameterError::ParameterError(const std::string& parameter, double value, const std::string& expected)
    : Error(fmt::format("invalid {} = {}: expected {}", parameter, value, expected)) {}

ParameterError::ParameterError(const std::string& parameter, const std::string& problem)
    : Error(fmt::format("invalid {}: {}", parameter, problem)) {}

void require_positive(const std::string& parameter, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) throw ParameterError(parameter, value, "a finite value > 0");
}

void require_non_negative(const std::string& parameter, double value) {
  if (!std::isfinite(value) || value < 0.0) throw ParameterError(parameter, value, "a finite value >= 0");
}

void require_in_half_open(const std::string& parameter, double value, double lo, double hi) {
  if (!std::isfinite(value) || !(value > lo && value <= hi))
    throw ParameterError(parameter, value, fmt::format("a value in ({}, {}]", lo, hi));
}

}  // namespace grancal
