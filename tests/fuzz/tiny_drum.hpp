#pragma once
// The tiny case (seeds.hpp) as a drum set-up, for the targets whose readers check against a
// case (beds, run checkpoints). Built once per process.
#include "grancal/drum/setup.hpp"
#include "grancal/spec/case.hpp"
#include "seeds.hpp"

namespace grancal::fuzz {

inline const drum::DrumSetup& tiny_setup() {
  static const drum::DrumSetup s = drum::make_setup(spec::parse_case(tiny_case, "tiny.toml", {}));
  return s;
}

}  // namespace grancal::fuzz
