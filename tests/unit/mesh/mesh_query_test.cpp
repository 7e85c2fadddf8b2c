#include "grancal/mesh/mesh_query.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "grancal/core/constants.hpp"
#include "grancal/core/random.hpp"
#include "grancal/mesh/drum_mesh.hpp"
#include "grancal/mesh/transform.hpp"
#include "unit/mesh/mesh_test_util.hpp"

namespace grancal::mesh {
namespace {

using testing::expect_near;

// A flat 8 x 8 grid of cell h = 0.1 in z = 0, optionally moved by a rigid transform.
struct Plane {
  RigidTransform pose;
  TriangleMesh mesh;
  Vec3 normal() const { return pose.apply_to_direction({0, 0, 1}); }
  Vec3 at(double x, double y, double height) const { return pose.apply({x, y, 0.0}) + normal() * height; }
};

Plane make_plane(const RigidTransform& pose) {
  TriangleSoup soup = testing::flat_grid(8, 0.1);
  for (TriangleVertices& t : soup)
    for (Vec3& v : t) v = pose.apply(v);
  return {pose, TriangleMesh::from_soup(soup)};
}

// One contact, equal to the analytic plane's: normal +-n, distance |height|, foot point.
void expect_single_plane_contact(const Plane& plane, double x, double y, double height, double radius) {
  const MeshQuery query(plane.mesh, 0.12);
  ContactBuffer out;
  const Vec3 centre = plane.at(x, y, height);
  query.find_contacts(centre, radius, out);
  ASSERT_EQ(out.size(), 1u) << "raw hits " << out.raw_hit_count() << " at (" << x << ", " << y << ")";
  EXPECT_GT(out.raw_hit_count(), 1u);  // several triangles were touched
  // Below the plane the normal flips; in the plane it is the triangles' normal.
  expect_near(out[0].normal, plane.normal() * (height < 0.0 ? -1.0 : 1.0), 1e-12);
  EXPECT_NEAR(out[0].distance, std::abs(height), 1e-12);
  expect_near(out[0].point, plane.at(x, y, 0.0), 1e-12);
}

const RigidTransform tilted{rotation_matrix(normalized(Vec3{0.3, -1.0, 0.4}), 0.9), {0.2, -0.1, 0.05}};

TEST(MeshQuery, SphereOverSharedEdgeOfFlatPlaneGetsOneContact) {
  for (const RigidTransform& pose : {RigidTransform{}, tilted}) {
    const Plane plane = make_plane(pose);
    const double h = 0.1;
    expect_single_plane_contact(plane, 3 * h, 3.5 * h, 0.04, 0.05);  // edge along y
    expect_single_plane_contact(plane, 3.5 * h, 3 * h, 0.04, 0.05);  // edge along x
    expect_single_plane_contact(plane, 3.5 * h, 3.5 * h, 0.04, 0.05);  // cell diagonal
  }
}

TEST(MeshQuery, SphereOverSharedVertexOfFlatPlaneGetsOneContact) {
  for (const RigidTransform& pose : {RigidTransform{}, tilted}) {
    const Plane plane = make_plane(pose);
    const double h = 0.1;
    expect_single_plane_contact(plane, 3 * h, 3 * h, 0.04, 0.05);
    expect_single_plane_contact(plane, 4 * h, 5 * h, 0.02, 0.19);  // reaches many triangles
    expect_single_plane_contact(plane, 3 * h, 3 * h, 0.0, 0.05);   // centre in the plane
  }
}

TEST(MeshQuery, AnywhereOverAFlatPlaneGivesTheAnalyticContact) {
  const Plane plane = make_plane(tilted);
  Random rng(7);
  for (int i = 0; i < 200; ++i)
    expect_single_plane_contact(plane, rng.uniform(0.1, 0.7), rng.uniform(0.1, 0.7), rng.uniform(-0.04, 0.04), 0.05);
}

TEST(MeshQuery, SphereAtConvexBoxEdgeGetsOneEdgeContact) {
  const TriangleMesh box = TriangleMesh::from_soup(testing::box_soup({0, 0, 0}, {1, 1, 1}));
  const MeshQuery query(box, 0.25);
  ContactBuffer out;
  query.find_contacts({0.5, -0.1, 1.1}, 0.2, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out.raw_hit_count(), 2u);  // both faces' triangles reach the edge
  EXPECT_EQ(out[0].feature, Feature::edge);
  expect_near(out[0].normal, normalized(Vec3{0, -1, 1}), 1e-15);
  EXPECT_NEAR(out[0].distance, std::sqrt(0.02), 1e-15);
  expect_near(out[0].point, Vec3{0.5, 0.0, 1.0}, 1e-15);
}

TEST(MeshQuery, SphereAtConvexBoxCornerGetsOneVertexContact) {
  const TriangleMesh box = TriangleMesh::from_soup(testing::box_soup({0, 0, 0}, {1, 1, 1}));
  const MeshQuery query(box, 0.25);
  ContactBuffer out;
  query.find_contacts({1.1, 1.1, 1.1}, 0.2, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_GE(out.raw_hit_count(), 3u);
  EXPECT_EQ(out[0].feature, Feature::vertex);
  expect_near(out[0].normal, normalized(Vec3{1, 1, 1}), 1e-15);
  EXPECT_NEAR(out[0].distance, std::sqrt(0.03), 1e-15);
}

TEST(MeshQuery, FaceContactNearConvexEdgeSuppressesTheEdge) {
  const TriangleMesh box = TriangleMesh::from_soup(testing::box_soup({0, 0, 0}, {1, 1, 1}));
  const MeshQuery query(box, 0.25);
  ContactBuffer out;
  query.find_contacts({0.5, 0.05, 1.1}, 0.2, out);  // over the top face, 0.05 from the edge
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out.raw_hit_count(), 2u);  // top face + the side face's edge
  EXPECT_EQ(out[0].feature, Feature::face);
  expect_near(out[0].normal, Vec3{0, 0, 1}, 1e-15);
  EXPECT_NEAR(out[0].distance, 0.1, 1e-15);
}

TEST(MeshQuery, ConcaveCornerGetsOneContactPerWall) {
  const TriangleMesh box = TriangleMesh::from_soup(testing::box_soup({0, 0, 0}, {1, 1, 1}, true));
  const MeshQuery query(box, 0.25);
  ContactBuffer out;
  query.find_contacts({0.5, 0.1, 0.1}, 0.15, out);  // inside, near floor and the y = 0 wall
  ASSERT_EQ(out.size(), 2u);
  for (const MeshContact& c : out) {
    EXPECT_EQ(c.feature, Feature::face);
    EXPECT_NEAR(c.distance, 0.1, 1e-15);
  }
  // Normals point from the wall to the centre: +z from the floor, +y from the wall.
  const bool floor_first = out[0].normal.z > 0.5;
  expect_near(out[floor_first ? 0 : 1].normal, Vec3{0, 0, 1}, 1e-15);
  expect_near(out[floor_first ? 1 : 0].normal, Vec3{0, 1, 0}, 1e-15);
}

TEST(MeshQuery, ContactFieldsAreConsistent) {
  DrumSpec s;
  s.diameter = 0.048;
  s.depth = 0.025;
  const TriangleMesh drum = TriangleMesh::from_soup(make_drum(s, false).shell);
  const MeshQuery query(drum, 0.002);
  ContactBuffer out;
  // Near the back rim, inside, at x = 0, a corner of the 72-gon: the two side facets
  // meeting there (a concave corner seen from inside) and the back disc.
  query.find_contacts({0.0, 0.012, -0.0235}, 0.001, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out.raw_hit_count(), 6u);
  for (const MeshContact& c : out) {
    EXPECT_NEAR(norm(c.normal), 1.0, 1e-15);
    expect_near(c.point + c.normal * c.distance, Vec3{0.0, 0.012, -0.0235}, 1e-15);
    EXPECT_LT(c.distance, 0.001);
  }
}

TEST(MeshQuery, SphereOutOfReachGetsNothing) {
  const TriangleMesh box = TriangleMesh::from_soup(testing::box_soup({0, 0, 0}, {1, 1, 1}));
  const MeshQuery query(box, 0.25);
  ContactBuffer out;
  query.find_contacts({3.0, 0.5, 0.5}, 0.2, out);
  EXPECT_TRUE(out.empty());
  query.find_contacts({0.5, 0.5, 0.5}, 0.2, out);  // box centre, 0.5 from every wall
  EXPECT_TRUE(out.empty());
}

// Random spheres near and away from the drum walls: binned and brute-force queries agree.
std::vector<std::pair<Vec3, double>> random_drum_spheres(std::size_t n) {
  Random rng(2024);
  std::vector<std::pair<Vec3, double>> spheres;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = rng.uniform(0.0003, 0.003);
    const double theta = rng.uniform(0.0, 2.0 * pi);
    const double rho = i % 3 == 0 ? rng.uniform(0.0, 0.026) : 0.024 + rng.uniform(-r, r);
    const double y = i % 4 == 0 ? 0.0125 * (rng.uniform() < 0.5 ? -1.0 : 1.0) + rng.uniform(-r, r) : rng.uniform(-0.014, 0.014);
    spheres.push_back({{rho * std::cos(theta), y, rho * std::sin(theta)}, r});
  }
  return spheres;
}

TriangleMesh thesis_drum_mesh() {
  DrumSpec s;
  s.diameter = 0.048;
  s.depth = 0.025;
  return TriangleMesh::from_soup(make_drum(s, false).shell);
}

void expect_same_contacts(const ContactBuffer& a, const ContactBuffer& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].triangle, b[i].triangle);
    EXPECT_EQ(a[i].feature, b[i].feature);
    EXPECT_EQ(a[i].feature_id, b[i].feature_id);
    EXPECT_EQ(a[i].point, b[i].point);
    EXPECT_EQ(a[i].distance, b[i].distance);
  }
}

TEST(MeshQuery, BroadphaseMatchesBruteForce) {
  const TriangleMesh drum = thesis_drum_mesh();
  for (double bin : {0.001, 0.002, 0.007}) {
    const MeshQuery query(drum, bin);
    ContactBuffer binned, brute;
    std::size_t with_contacts = 0, multiple = 0;
    for (const auto& [centre, radius] : random_drum_spheres(1000)) {
      query.find_contacts(centre, radius, binned);
      query.find_contacts_brute_force(centre, radius, brute);
      expect_same_contacts(binned, brute);
      with_contacts += binned.empty() ? 0 : 1;
      multiple += binned.size() > 1 ? 1 : 0;
    }
    EXPECT_GT(with_contacts, 300u);  // the sample exercises real contacts
    EXPECT_GT(multiple, 10u);        // including rim (two-wall) contacts
  }
}

TEST(MeshQuery, TooFineBinsAreCoarsenedAndStillCorrect) {
  const TriangleMesh plane = TriangleMesh::from_soup(testing::flat_grid(4, 10.0));
  const MeshQuery query(plane, 1e-4);
  const auto n = query.bin_counts();
  EXPECT_LE(std::int64_t{n[0]} * n[1] * n[2], MeshQuery::max_bins);
  EXPECT_GT(query.bin_size(), 1e-4);
  ContactBuffer binned, brute;
  query.find_contacts({12.3, 17.0, 0.5}, 1.0, binned);
  query.find_contacts_brute_force({12.3, 17.0, 0.5}, 1.0, brute);
  ASSERT_EQ(binned.size(), 1u);
  expect_same_contacts(binned, brute);
}

TEST(MeshQuery, ConcurrentQueriesFromSeveralThreadsAgree) {
  const TriangleMesh drum = thesis_drum_mesh();
  const MeshQuery query(drum, 0.002);
  const auto spheres = random_drum_spheres(2000);
  std::vector<std::size_t> expected(spheres.size());
  {
    ContactBuffer out;
    for (std::size_t i = 0; i < spheres.size(); ++i) {
      query.find_contacts(spheres[i].first, spheres[i].second, out);
      expected[i] = out.size() * 1000 + (out.empty() ? 0 : out[0].triangle % 1000);
    }
  }
  std::vector<std::size_t> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int w = 0; w < 4; ++w)
    threads.emplace_back([&, w] {
      ContactBuffer out;
      for (int pass = 0; pass < 3; ++pass)
        for (std::size_t i = static_cast<std::size_t>(w); i < spheres.size(); i += 2) {
          query.find_contacts(spheres[i].first, spheres[i].second, out);
          const std::size_t got = out.size() * 1000 + (out.empty() ? 0 : out[0].triangle % 1000);
          if (got != expected[i]) ++mismatches[static_cast<std::size_t>(w)];
        }
    });
  for (std::thread& t : threads) t.join();
  for (std::size_t m : mismatches) EXPECT_EQ(m, 0u);
}

}  // namespace
}  // namespace grancal::mesh
