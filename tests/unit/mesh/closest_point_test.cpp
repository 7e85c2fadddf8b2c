#include "grancal/mesh/closest_point.hpp"

#include <gtest/gtest.h>

#include <array>
#include <limits>

#include "grancal/core/random.hpp"

namespace grancal::mesh {
namespace {

const Vec3 A{0.1, -0.2, 0.3}, B{1.4, 0.1, 0.0}, C{0.3, 1.2, 0.5};

// Smallest distance from p to points sampled on a barycentric grid of the triangle.
double sampled_distance(const Vec3& p, int n) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
      best = std::min(best, norm(p - (A + (B - A) * u + (C - A) * v)));
    }
  return best;
}

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const double s = std::clamp(dot(p - a, b - a) / norm2(b - a), 0.0, 1.0);
  return norm(p - (a + (b - a) * s));
}

const Vec3& corner(int k) { return k == 0 ? A : (k == 1 ? B : C); }

TEST(ClosestPoint, ClassifiesEachRegion) {
  const Vec3 n = normalized(cross(B - A, C - A));
  const Vec3 centroid = (A + B + C) / 3.0;
  struct Case {
    Vec3 p;
    Feature feature;
    int local;
  };
  const std::array<Case, 7> cases{{
      {centroid + n * 0.7, Feature::face, 0},
      {A + (A - centroid) * 0.5 + n * 0.2, Feature::vertex, 0},
      {B + (B - centroid) * 0.5 - n * 0.2, Feature::vertex, 1},
      {C + (C - centroid) * 0.5, Feature::vertex, 2},
      {(A + B) * 0.5 + normalized(cross(B - A, n)) * 0.3, Feature::edge, 0},
      {(B + C) * 0.5 + normalized(cross(C - B, n)) * 0.3, Feature::edge, 1},
      {(C + A) * 0.5 + normalized(cross(A - C, n)) * 0.3 + n, Feature::edge, 2},
  }};
  for (const Case& c : cases) {
    const ClosestPoint cp = closest_point_on_triangle(c.p, A, B, C);
    EXPECT_EQ(cp.feature, c.feature);
    EXPECT_EQ(cp.local, c.local);
  }
}

// Random points all around the triangle: the closest point is no farther than any
// sampled point, within the sampling resolution of the true minimum, and lies on the
// feature it names.
TEST(ClosestPoint, AgreesWithBruteForceSampling) {
  Random rng(12345);
  const int n = 300;
  const double resolution = 2.0 / n;  // sampling grid spacing bound (edges < 2)
  int seen[3] = {0, 0, 0};
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 p{rng.uniform(-1.5, 2.5), rng.uniform(-1.5, 2.5), rng.uniform(-1.0, 1.5)};
    const ClosestPoint cp = closest_point_on_triangle(p, A, B, C);
    const double d = norm(p - cp.point);
    const double sampled = sampled_distance(p, n);
    EXPECT_LE(d, sampled + 1e-12);
    EXPECT_GE(d, sampled - resolution);
    ++seen[static_cast<int>(cp.feature)];
    switch (cp.feature) {
      case Feature::vertex: EXPECT_LT(norm(cp.point - corner(cp.local)), 1e-15); break;
      case Feature::edge:
        EXPECT_LT(distance_to_segment(cp.point, corner(cp.local), corner((cp.local + 1) % 3)), 1e-14);
        break;
      case Feature::face: {
        // Strictly inside: farther from every edge line than rounding.
        for (int k = 0; k < 3; ++k) EXPECT_GT(distance_to_segment(cp.point, corner(k), corner((k + 1) % 3)), 0.0);
        EXPECT_NEAR(dot(cp.point - A, normalized(cross(B - A, C - A))), 0.0, 1e-15);
        break;
      }
    }
  }
  for (int f = 0; f < 3; ++f) EXPECT_GT(seen[f], 10) << "every region should be sampled; feature " << f;
}

}  // namespace
}  // namespace grancal::mesh
