#pragma once
// Closest point on a triangle to a point, with the Voronoi region (feature) it lies in:
// C. Ericson, Real-Time Collision Detection (2005), section 5.1.5, ClosestPtPointTriangle.
// Pure geometry, inline: it runs for every sphere near a wall every step.
#include <cstdint>

#include "grancal/core/vec3.hpp"

namespace grancal::mesh {

enum class Feature : std::uint8_t { face = 0, edge = 1, vertex = 2 };

struct ClosestPoint {
  Vec3 point;
  Feature feature = Feature::face;
  // Feature::vertex: the corner (0 = a, 1 = b, 2 = c); Feature::edge: the local edge
  // k joining corners k and (k + 1) % 3 (0 = ab, 1 = bc, 2 = ca); Feature::face: 0.
  std::uint8_t local = 0;
};

inline ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, Feature::vertex, 0};  // vertex region a

  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, Feature::vertex, 1};  // vertex region b

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + ab * (d1 / (d1 - d3)), Feature::edge, 0};  // edge ab

  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, Feature::vertex, 2};  // vertex region c

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + ac * (d2 / (d2 - d6)), Feature::edge, 2};  // edge ca

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return {b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), Feature::edge, 1};  // edge bc

  // Face region: barycentric (u, v, w) = (va, vb, vc) / (va + vb + vc).
  const double denom = 1.0 / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), Feature::face, 0};
}

}  // namespace grancal::mesh
