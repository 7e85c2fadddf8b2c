#include "grancal/sim/state.hpp"

namespace grancal {

int State::contact_count() const {
  int n = pairs.contacts();
  for (std::uint8_t t : wall_touching) n += t;
  for (std::uint8_t c : mesh_contact_count) n += c;
  return n;
}

}  // namespace grancal
