#pragma once
// A run that was carried out but failed (lost its bed, produced nothing to measure): the
// CLI exits 1 for it, not 2 (bad input). docs/CLI.md lists the exit codes.
#include "grancal/core/error.hpp"

namespace grancal {

class RunFailed : public Error {
 public:
  using Error::Error;
};

}  // namespace grancal
