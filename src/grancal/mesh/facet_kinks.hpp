#pragma once
// The kinks of a faceted drum side: the angles between the normals of neighbouring side
// facets (triangles sharing an edge whose normals are nearly perpendicular to the drum's
// axis). A regular N-gon drum has N kinks of 360/N degrees; the triangles that split one
// flat facet meet at no kink and are not counted. At the onset of wall slip each kink grips
// the bed (docs/VALIDATION.md, "Drum walls at the slip onset"), so a run reports them.
#include <cstddef>

#include "grancal/mesh/triangle_mesh.hpp"

namespace grancal::mesh {

struct FacetKinks {
  std::size_t count = 0;  // edges between side facets that meet at an angle
  double median_deg = 0.0;  // NaN when count == 0
  double max_deg = 0.0;     // NaN when count == 0
};

// Side facets: |n . axis| <= max_axial_normal (axis need not be unit length). Kinks below
// min_kink_deg (coplanar halves of one facet, rounding) are not kinks. The angle between
// two facets is that of their normals up to orientation, so it lies in [0, 90] deg.
FacetKinks side_facet_kinks(const TriangleMesh& mesh, const Vec3& axis, double max_axial_normal = 0.1,
                            double min_kink_deg = 1e-3);

}  // namespace grancal::mesh
