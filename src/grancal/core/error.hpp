#pragma once
// Errors carry their context. An InputError points at the file and line (and column where
// known) of the bad input; a ParameterError names the parameter and the offending value.
#include <stdexcept>
#include <string>

namespace grancal {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SourceLocation {
  std::string file;  // empty when the value came from the command line or code
  int line = 0;      // 1-based; 0 = unknown
  int column = 0;    // 1-based; 0 = unknown
  std::string str() const;
};

class InputError : public Error {
 public:
  InputError(SourceLocation where, const std::string& what);
  const SourceLocation& where() const { return where_; }

 private:
  SourceLocation where_;
};

class ParameterError : public Error {
 public:
  ParameterError(const std::string& parameter, double value, const std::string& expected);
  ParameterError(const std::string& parameter, const std::string& problem);
};

// Throws ParameterError unless value is finite and > 0.
void require_positive(const std::string& parameter, double value);
// Throws ParameterError unless value is finite and >= 0.
void require_non_negative(const std::string& parameter, double value);
// Throws ParameterError unless lo < value <= hi (finite).
void require_in_half_open(const std::string& parameter, double value, double lo, double hi);

}  // namespace grancal
