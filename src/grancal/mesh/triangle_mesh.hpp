#pragma once
// An indexed triangle mesh: welded vertices, triangles as vertex indices, and the
// undirected edges with the triangles that use them (edge adjacency).
//
// Conventions: triangle t has vertices v[0], v[1], v[2]; its local edge k joins v[k] and
// v[(k + 1) % 3]; its unit normal follows the right-hand rule of that order.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "grancal/core/vec3.hpp"

namespace grancal::mesh {

using TriangleVertices = std::array<Vec3, 3>;  // one triangle by its corner positions
using TriangleSoup = std::vector<TriangleVertices>;
using VertexIndices = std::array<std::uint32_t, 3>;

inline constexpr std::uint32_t no_triangle = 0xffffffffu;

struct Aabb {
  Vec3 lo, hi;  // both zero for an empty mesh
};

struct Edge {
  std::array<std::uint32_t, 2> vertices{};  // sorted: vertices[0] < vertices[1]
  std::array<std::uint32_t, 2> triangles{no_triangle, no_triangle};  // first two users
  std::uint32_t use_count = 0;     // triangles using the edge (2 in a closed manifold)
  std::uint32_t forward_uses = 0;  // uses traversing vertices[0] -> vertices[1]
};

struct MeshBuildOptions {
  // Vertices closer than weld_relative_tolerance * (bounding-box diagonal) are merged
  // into one; 0 merges only identical positions.
  double weld_relative_tolerance = 1e-9;
  // A triangle is degenerate (zero area) when |(b - a) x (c - a)| <= this * (longest edge)^2,
  // or when two of its corners weld to the same vertex. Degenerate triangles are dropped.
  double degenerate_relative_area = 1e-12;
};

class TriangleMesh {
 public:
  TriangleMesh() = default;
  // Welds the corners, drops degenerate triangles (counted in degenerate_dropped()) and
  // builds the edge adjacency. Throws ParameterError for non-finite corners.
  static TriangleMesh from_soup(std::span<const TriangleVertices> soup, const MeshBuildOptions& options = {});

  std::size_t triangle_count() const { return triangles_.size(); }
  std::size_t vertex_count() const { return vertices_.size(); }
  std::size_t edge_count() const { return edges_.size(); }
  bool empty() const { return triangles_.empty(); }

  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<VertexIndices>& triangles() const { return triangles_; }
  TriangleVertices triangle_vertices(std::size_t t) const;
  Vec3 unit_normal(std::size_t t) const;
  double area(std::size_t t) const;
  // Edge ids of triangle t's local edges 0, 1, 2.
  const std::array<std::uint32_t, 3>& triangle_edges(std::size_t t) const { return triangle_edges_[t]; }
  const Edge& edge(std::size_t id) const { return edges_[id]; }
  const std::vector<Edge>& edges() const { return edges_; }

  Aabb bounding_box() const { return bbox_; }
  // Closed (watertight): non-empty and every edge is shared by exactly two triangles.
  bool is_closed() const;
  // Every edge shared by two triangles is traversed in opposite directions by them.
  bool is_consistently_oriented() const;
  std::size_t boundary_edge_count() const;      // edges used by one triangle
  std::size_t non_manifold_edge_count() const;  // edges used by more than two
  std::size_t degenerate_dropped() const { return degenerate_dropped_; }

  TriangleSoup to_soup() const;

 private:
  std::vector<Vec3> vertices_;
  std::vector<VertexIndices> triangles_;
  std::vector<std::array<std::uint32_t, 3>> triangle_edges_;
  std::vector<Edge> edges_;
  Aabb bbox_;
  std::size_t degenerate_dropped_ = 0;

  void build_edges();
};

Aabb bounding_box(std::span<const TriangleVertices> soup);

}  // namespace grancal::mesh
