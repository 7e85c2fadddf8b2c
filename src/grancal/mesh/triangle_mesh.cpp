#include "grancal/mesh/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "grancal/core/error.hpp"

namespace grancal::mesh {

namespace {

Vec3 component_min(const Vec3& a, const Vec3& b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
Vec3 component_max(const Vec3& a, const Vec3& b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }

Aabb bounding_box_of(std::span<const Vec3> points) {
  if (points.empty()) return {};
  Aabb box{points[0], points[0]};
  for (const Vec3& p : points) {
    box.lo = component_min(box.lo, p);
    box.hi = component_max(box.hi, p);
  }
  return box;
}

// Merges points within `tolerance` of an already kept point, using a hash grid with
// cells no smaller than the tolerance so that the 27 neighbouring cells hold every
// candidate.
class VertexWelder {
 public:
  VertexWelder(const Aabb& box, double tolerance) : origin_(box.lo), tolerance2_(tolerance * tolerance) {
    const double diagonal = norm(box.hi - box.lo);
    cell_ = std::max({tolerance, 1e-9 * diagonal, 1e-300});
    if (diagonal == 0.0) cell_ = 1.0;
  }

  std::uint32_t index_of(const Vec3& p) {
    const std::array<std::int64_t, 3> c = cell_of(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          auto it = grid_.find(key(c[0] + dx, c[1] + dy, c[2] + dz));
          if (it == grid_.end()) continue;
          for (std::uint32_t i : it->second)
            if (norm2(points_[i] - p) <= tolerance2_) return i;
        }
    const auto index = static_cast<std::uint32_t>(points_.size());
    points_.push_back(p);
    grid_[key(c[0], c[1], c[2])].push_back(index);
    return index;
  }

  std::vector<Vec3> take_points() { return std::move(points_); }

 private:
  Vec3 origin_;
  double tolerance2_;
  double cell_ = 1.0;
  std::vector<Vec3> points_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> grid_;

  std::array<std::int64_t, 3> cell_of(const Vec3& p) const {
    const Vec3 d = (p - origin_) / cell_;
    return {static_cast<std::int64_t>(std::floor(d.x)), static_cast<std::int64_t>(std::floor(d.y)),
            static_cast<std::int64_t>(std::floor(d.z))};
  }
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    // Cells are at most ~1e9 per axis; mix the three into one 64-bit key (collisions are
    // harmless: the distance test decides).
    const auto ux = static_cast<std::uint64_t>(x), uy = static_cast<std::uint64_t>(y), uz = static_cast<std::uint64_t>(z);
    return (ux * 0x9E3779B97F4A7C15ull) ^ (uy * 0xC2B2AE3D27D4EB4Full) ^ (uz * 0x165667B19E3779F9ull);
  }
};

bool is_degenerate(const std::vector<Vec3>& v, const VertexIndices& t, double relative_area) {
  if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) return true;
  const Vec3 ab = v[t[1]] - v[t[0]], ac = v[t[2]] - v[t[0]], bc = v[t[2]] - v[t[1]];
  const double longest2 = std::max({norm2(ab), norm2(ac), norm2(bc)});
  return norm(cross(ab, ac)) <= relative_area * longest2;
}

}  // namespace

Aabb bounding_box(std::span<const TriangleVertices> soup) {
  if (soup.empty()) return {};
  Aabb box{soup[0][0], soup[0][0]};
  for (const TriangleVertices& t : soup)
    for (const Vec3& p : t) {
      box.lo = component_min(box.lo, p);
      box.hi = component_max(box.hi, p);
    }
  return box;
}

TriangleMesh TriangleMesh::from_soup(std::span<const TriangleVertices> soup, const MeshBuildOptions& options) {
  for (const TriangleVertices& t : soup)
    for (const Vec3& p : t)
      if (!isfinite(p)) throw ParameterError("mesh vertex", "coordinates must be finite");
  require_non_negative("weld relative tolerance", options.weld_relative_tolerance);
  require_non_negative("degenerate relative area", options.degenerate_relative_area);

  const Aabb box = mesh::bounding_box(soup);
  VertexWelder welder(box, options.weld_relative_tolerance * norm(box.hi - box.lo));
  std::vector<VertexIndices> welded;
  welded.reserve(soup.size());
  for (const TriangleVertices& t : soup) welded.push_back({welder.index_of(t[0]), welder.index_of(t[1]), welder.index_of(t[2])});

  TriangleMesh mesh;
  mesh.vertices_ = welder.take_points();
  mesh.triangles_.reserve(welded.size());
  for (const VertexIndices& t : welded) {
    if (is_degenerate(mesh.vertices_, t, options.degenerate_relative_area))
      ++mesh.degenerate_dropped_;
    else
      mesh.triangles_.push_back(t);
  }
  mesh.bbox_ = bounding_box_of(mesh.vertices_);
  mesh.build_edges();
  return mesh;
}

void TriangleMesh::build_edges() {
  std::unordered_map<std::uint64_t, std::uint32_t> edge_ids;
  edge_ids.reserve(triangles_.size() * 2);
  triangle_edges_.assign(triangles_.size(), {});
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = triangles_[t][k], b = triangles_[t][(k + 1) % 3];
      const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
      const std::uint64_t key = (static_cast<std::uint64_t>(lo) << 32) | hi;
      auto [it, inserted] = edge_ids.try_emplace(key, static_cast<std::uint32_t>(edges_.size()));
      if (inserted) edges_.push_back(Edge{{lo, hi}, {no_triangle, no_triangle}, 0, 0});
      Edge& e = edges_[it->second];
      if (e.use_count < 2) e.triangles[e.use_count] = static_cast<std::uint32_t>(t);
      ++e.use_count;
      if (a == lo) ++e.forward_uses;
      triangle_edges_[t][k] = it->second;
    }
  }
}

TriangleVertices TriangleMesh::triangle_vertices(std::size_t t) const {
  const VertexIndices& i = triangles_[t];
  return {vertices_[i[0]], vertices_[i[1]], vertices_[i[2]]};
}

Vec3 TriangleMesh::unit_normal(std::size_t t) const {
  const TriangleVertices v = triangle_vertices(t);
  return normalized(cross(v[1] - v[0], v[2] - v[0]));
}

double TriangleMesh::area(std::size_t t) const {
  const TriangleVertices v = triangle_vertices(t);
  return 0.5 * norm(cross(v[1] - v[0], v[2] - v[0]));
}

bool TriangleMesh::is_closed() const {
  return !triangles_.empty() && std::all_of(edges_.begin(), edges_.end(), [](const Edge& e) { return e.use_count == 2; });
}

bool TriangleMesh::is_consistently_oriented() const {
  return std::all_of(edges_.begin(), edges_.end(), [](const Edge& e) { return e.use_count != 2 || e.forward_uses == 1; });
}

std::size_t TriangleMesh::boundary_edge_count() const {
  return static_cast<std::size_t>(std::count_if(edges_.begin(), edges_.end(), [](const Edge& e) { return e.use_count == 1; }));
}

std::size_t TriangleMesh::non_manifold_edge_count() const {
  return static_cast<std::size_t>(std::count_if(edges_.begin(), edges_.end(), [](const Edge& e) { return e.use_count > 2; }));
}

TriangleSoup TriangleMesh::to_soup() const {
  TriangleSoup soup;
  soup.reserve(triangles_.size());
  for (std::size_t t = 0; t < triangles_.size(); ++t) soup.push_back(triangle_vertices(t));
  return soup;
}

}  // namespace grancal::mesh
