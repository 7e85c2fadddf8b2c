#include "grancal/sim/state.hpp"

namespace grancal {

int State::contact_count() const {
  int n = pairs.contacts();
  for (std::uint8_t t : wall_touching) n += t;
  return n;
}

}  // namespace grancal
