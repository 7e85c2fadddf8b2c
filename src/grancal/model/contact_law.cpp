#include "grancal/model/contact_law.hpp"

namespace grancal {

const char* to_string(RollingModel m) {
  switch (m) {
    case RollingModel::none: return "none";
    case RollingModel::cdt: return "cdt";
    case RollingModel::epsd2: return "epsd2";
  }
  return "?";
}

}  // namespace grancal
