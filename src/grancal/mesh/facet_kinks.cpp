#include "grancal/mesh/facet_kinks.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::mesh {

FacetKinks side_facet_kinks(const TriangleMesh& mesh, const Vec3& axis, double max_axial_normal, double min_kink_deg) {
  if (!(norm(axis) > 0.0)) throw ParameterError("side_facet_kinks: axis", "must be non-zero");
  const Vec3 a = normalized(axis);
  auto is_side = [&](std::uint32_t t) { return std::abs(dot(mesh.unit_normal(t), a)) <= max_axial_normal; };
  std::vector<double> kinks;
  for (const Edge& e : mesh.edges()) {
    if (e.use_count != 2 || !is_side(e.triangles[0]) || !is_side(e.triangles[1])) continue;
    const double c = std::abs(dot(mesh.unit_normal(e.triangles[0]), mesh.unit_normal(e.triangles[1])));
    // the angle from the cross product: acos loses precision for small kinks
    const double s = norm(cross(mesh.unit_normal(e.triangles[0]), mesh.unit_normal(e.triangles[1])));
    const double deg = std::atan2(s, c) * 180.0 / pi;
    if (deg >= min_kink_deg) kinks.push_back(deg);
  }
  FacetKinks k;
  k.count = kinks.size();
  if (kinks.empty()) {
    k.median_deg = k.max_deg = NAN;
    return k;
  }
  std::sort(kinks.begin(), kinks.end());
  const std::size_t n = kinks.size();
  k.median_deg = n % 2 == 1 ? kinks[n / 2] : 0.5 * (kinks[n / 2 - 1] + kinks[n / 2]);
  k.max_deg = kinks.back();
  return k;
}

}  // namespace grancal::mesh
