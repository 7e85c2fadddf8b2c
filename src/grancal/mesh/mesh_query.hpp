#pragma once
// Sphere-against-mesh contact geometry (no forces): a uniform-grid broadphase over the
// mesh's bounding box and closest-point narrowphase, with one contact per touched surface
// feature.
//
// One contact per touching surface region. Every triangle within reach gives its closest
// point and the feature that point lies on (face, edge or vertex; closest_point.hpp). Such a
// hit is a true contact only if it is a local minimum of the distance from the sphere centre
// over the surface around it. The distance restricted to one triangle is convex, so a point
// q on a feature is a local minimum exactly when no triangle containing that feature has a
// closer point (if one had, the distance would fall moving from q towards that point). Hence
// the rule, applied to the hits sorted by triangle index (so that the result does not depend
// on the order the broadphase visits triangles):
//   1. a face hit is always kept (only its own triangle contains an interior point);
//   2. an edge hit is dropped when a triangle sharing that (welded) edge has a strictly
//      closer point; a vertex hit, when a triangle sharing that vertex has one;
//   3. of the remaining hits, one is kept per edge id and per vertex id, and a hit whose
//      point coincides (within 1e-6 * radius) with an already kept contact is dropped;
//      faces are taken first, then edges, then vertices. This removes the ties that
//      rounding spreads over several triangles when the centre lies exactly over an edge
//      or a vertex.
// So a sphere across an edge or over a vertex of a flat or convex region gets one contact;
// where the surface is concave (e.g. the drum's side meeting an end disc) it gets one per
// wall it touches. The rule relies on adjacency: surfaces that meet without sharing welded
// vertices (T-junctions, separately meshed parts) are treated as separate walls.
//
// Queries are const and keep no state: call them from several threads at once, each thread
// with its own ContactBuffer. After the buffer's first few uses a query does not allocate.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "grancal/core/vec3.hpp"
#include "grancal/mesh/closest_point.hpp"
#include "grancal/mesh/triangle_mesh.hpp"

namespace grancal::mesh {

struct MeshContact {
  Vec3 point;        // closest point on the mesh
  Vec3 normal;       // unit, from the wall towards the sphere centre
  double distance;   // |centre - point|; the overlap is radius - distance
  std::uint32_t triangle;    // triangle that produced the contact
  std::uint32_t feature_id;  // face: the triangle; edge: the mesh edge id; vertex: the mesh vertex id
  Feature feature;
  std::uint8_t local;  // corner or local edge within `triangle` (see ClosestPoint)
};

// Reusable per-thread output of MeshQuery::find_contacts.
class ContactBuffer {
 public:
  ContactBuffer();
  std::span<const MeshContact> contacts() const { return contacts_; }
  std::size_t size() const { return contacts_.size(); }
  bool empty() const { return contacts_.empty(); }
  const MeshContact& operator[](std::size_t i) const { return contacts_[i]; }
  auto begin() const { return contacts_.begin(); }
  auto end() const { return contacts_.end(); }
  // Raw triangle hits of the last query, before resolution (for diagnostics and tests).
  std::size_t raw_hit_count() const { return hits_.size(); }

 private:
  friend class MeshQuery;
  struct Hit {
    Vec3 point;
    double distance2;
    std::uint32_t triangle;
    Feature feature;
    std::uint8_t local;
  };
  std::vector<Hit> hits_;
  std::vector<MeshContact> contacts_;
};

class MeshQuery {
 public:
  // Copies the mesh geometry and bins every triangle (by its bounding box) into a uniform
  // grid of cubic bins of side bin_size over the mesh bounding box; choose bin_size about
  // the largest particle diameter. If that would give more than max_bins bins, the bin
  // size is enlarged (logged).
  MeshQuery(const TriangleMesh& mesh, double bin_size);

  // Contacts of the sphere (centre, radius) with the mesh: features closer than radius.
  void find_contacts(const Vec3& centre, double radius, ContactBuffer& out) const;
  // Same result by testing every triangle (reference for tests; O(triangle count)).
  void find_contacts_brute_force(const Vec3& centre, double radius, ContactBuffer& out) const;
  // Distance from the point to the nearest point of the mesh if that is below reach, else
  // reach (the engine's clearance test: a sphere this far from every mesh cannot touch one
  // until it or the mesh has moved that far).
  double distance_within(const Vec3& centre, double reach) const;
  // Largest distance of a vertex from the line through point along the unit vector axis.
  double max_distance_from_line(const Vec3& point, const Vec3& axis) const;

  std::size_t triangle_count() const { return geometry_.size(); }
  double bin_size() const { return bin_size_; }
  std::array<std::int32_t, 3> bin_counts() const { return bins_; }
  std::size_t max_triangles_per_bin() const;

  static constexpr std::int64_t max_bins = std::int64_t{1} << 22;

 private:
  struct TriangleGeometry {
    Vec3 a, b, c, normal;  // corners and right-hand unit normal
  };
  std::vector<TriangleGeometry> geometry_;
  std::vector<VertexIndices> corner_ids_;                    // per triangle: mesh vertex ids
  std::vector<std::array<std::uint32_t, 3>> edge_ids_;       // per triangle: mesh edge ids
  std::vector<std::uint32_t> edge_triangle_start_, edge_triangles_;      // CSR: triangles of each edge
  std::vector<std::uint32_t> vertex_triangle_start_, vertex_triangles_;  // CSR: triangles at each vertex
  std::vector<std::array<std::int32_t, 3>> first_bin_;       // per triangle: lowest bin it is in
  std::vector<std::uint32_t> bin_start_;                     // CSR offsets, size bins + 1
  std::vector<std::uint32_t> bin_triangles_;
  Aabb bounds_;
  double bin_size_ = 1.0, inverse_bin_ = 1.0;
  std::array<std::int32_t, 3> bins_{1, 1, 1};

  std::int32_t bin_coordinate(double x, int axis) const;
  std::size_t bin_index(std::int32_t i, std::int32_t j, std::int32_t k) const;
  void choose_bins(double bin_size);
  void fill_bins();
  // Calls visit(t) once for every triangle binned within reach of centre; false (and no
  // call) when the mesh is empty, reach is not positive or the centre is out of reach.
  template <typename Visit>
  bool for_each_triangle_near(const Vec3& centre, double reach, Visit&& visit) const;
  void test_triangle(std::uint32_t t, const Vec3& centre, double radius, std::vector<ContactBuffer::Hit>& hits) const;
  void build_adjacency(const TriangleMesh& mesh);
  void resolve_hits(const Vec3& centre, double radius, ContactBuffer& out) const;
  bool is_local_minimum(const ContactBuffer::Hit& hit, const std::vector<ContactBuffer::Hit>& sorted_hits) const;
  MeshContact make_contact(const ContactBuffer::Hit& hit, const Vec3& centre) const;
};

}  // namespace grancal::mesh
