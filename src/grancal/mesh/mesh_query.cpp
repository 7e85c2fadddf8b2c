#include "grancal/mesh/mesh_query.hpp"

#include <algorithm>
#include <cmath>

#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"

namespace grancal::mesh {

ContactBuffer::ContactBuffer() {
  hits_.reserve(64);
  contacts_.reserve(16);
}

MeshQuery::MeshQuery(const TriangleMesh& mesh, double bin_size) {
  require_positive("mesh bin size", bin_size);
  const std::size_t n = mesh.triangle_count();
  geometry_.reserve(n);
  for (std::size_t t = 0; t < n; ++t) {
    const TriangleVertices v = mesh.triangle_vertices(t);
    geometry_.push_back({v[0], v[1], v[2], mesh.unit_normal(t)});
  }
  corner_ids_ = mesh.triangles();
  edge_ids_.reserve(n);
  for (std::size_t t = 0; t < n; ++t) edge_ids_.push_back(mesh.triangle_edges(t));
  build_adjacency(mesh);
  bounds_ = mesh.bounding_box();
  choose_bins(bin_size);
  fill_bins();
}

namespace {
// Compressed rows: for each key k, values[start[k] .. start[k + 1]).
void build_csr(std::size_t keys, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
               std::vector<std::uint32_t>& start, std::vector<std::uint32_t>& values) {
  start.assign(keys + 1, 0);
  for (const auto& [key, value] : pairs) ++start[key + 1];
  for (std::size_t k = 0; k < keys; ++k) start[k + 1] += start[k];
  values.resize(pairs.size());
  std::vector<std::uint32_t> cursor(start.begin(), start.end() - 1);
  for (const auto& [key, value] : pairs) values[cursor[key]++] = value;
}
}  // namespace

void MeshQuery::build_adjacency(const TriangleMesh& mesh) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> at_edge, at_vertex;
  at_edge.reserve(3 * mesh.triangle_count());
  at_vertex.reserve(3 * mesh.triangle_count());
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      at_edge.emplace_back(edge_ids_[t][k], static_cast<std::uint32_t>(t));
      at_vertex.emplace_back(corner_ids_[t][k], static_cast<std::uint32_t>(t));
    }
  build_csr(mesh.edge_count(), at_edge, edge_triangle_start_, edge_triangles_);
  build_csr(mesh.vertex_count(), at_vertex, vertex_triangle_start_, vertex_triangles_);
}

void MeshQuery::choose_bins(double requested) {
  const Vec3 extent = bounds_.hi - bounds_.lo;
  double size = requested;
  auto count = [&](double s) {
    std::array<std::int64_t, 3> c{};
    for (int a = 0; a < 3; ++a) c[a] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(extent[a] / s)));
    return c;
  };
  auto total = [](const std::array<std::int64_t, 3>& c) { return c[0] * c[1] * c[2]; };
  while (total(count(size)) > max_bins) size *= 1.25;
  if (size != requested)
    log::info("mesh broadphase: bin size enlarged from {} to {} to stay within {} bins", requested, size, max_bins);
  const auto c = count(size);
  for (int a = 0; a < 3; ++a) bins_[a] = static_cast<std::int32_t>(c[a]);
  bin_size_ = size;
  inverse_bin_ = 1.0 / size;
}

std::int32_t MeshQuery::bin_coordinate(double x, int axis) const {
  const double b = std::floor((x - bounds_.lo[axis]) * inverse_bin_);
  if (!(b > 0.0)) return 0;  // also catches NaN
  if (b >= static_cast<double>(bins_[axis] - 1)) return bins_[axis] - 1;
  return static_cast<std::int32_t>(b);
}

std::size_t MeshQuery::bin_index(std::int32_t i, std::int32_t j, std::int32_t k) const {
  return (static_cast<std::size_t>(k) * static_cast<std::size_t>(bins_[1]) + static_cast<std::size_t>(j)) *
             static_cast<std::size_t>(bins_[0]) +
         static_cast<std::size_t>(i);
}

void MeshQuery::fill_bins() {
  const std::size_t bin_total = static_cast<std::size_t>(bins_[0]) * bins_[1] * bins_[2];
  std::vector<std::array<std::int32_t, 3>> last_bin(geometry_.size());
  first_bin_.resize(geometry_.size());
  for (std::size_t t = 0; t < geometry_.size(); ++t) {
    const TriangleGeometry& g = geometry_[t];
    for (int a = 0; a < 3; ++a) {
      first_bin_[t][a] = bin_coordinate(std::min({g.a[a], g.b[a], g.c[a]}), a);
      last_bin[t][a] = bin_coordinate(std::max({g.a[a], g.b[a], g.c[a]}), a);
    }
  }
  // Two passes (count, then place) into compressed rows: bin b holds
  // bin_triangles_[bin_start_[b] .. bin_start_[b + 1]).
  auto for_each_bin_of = [&](std::size_t t, auto&& visit) {
    for (std::int32_t k = first_bin_[t][2]; k <= last_bin[t][2]; ++k)
      for (std::int32_t j = first_bin_[t][1]; j <= last_bin[t][1]; ++j)
        for (std::int32_t i = first_bin_[t][0]; i <= last_bin[t][0]; ++i) visit(bin_index(i, j, k));
  };
  bin_start_.assign(bin_total + 1, 0);
  for (std::size_t t = 0; t < geometry_.size(); ++t) for_each_bin_of(t, [&](std::size_t b) { ++bin_start_[b + 1]; });
  for (std::size_t b = 0; b < bin_total; ++b) bin_start_[b + 1] += bin_start_[b];
  bin_triangles_.resize(bin_start_[bin_total]);
  std::vector<std::uint32_t> cursor(bin_start_.begin(), bin_start_.end() - 1);
  for (std::size_t t = 0; t < geometry_.size(); ++t)
    for_each_bin_of(t, [&](std::size_t b) { bin_triangles_[cursor[b]++] = static_cast<std::uint32_t>(t); });
}

std::size_t MeshQuery::max_triangles_per_bin() const {
  std::size_t most = 0;
  for (std::size_t b = 0; b + 1 < bin_start_.size(); ++b) most = std::max<std::size_t>(most, bin_start_[b + 1] - bin_start_[b]);
  return most;
}

void MeshQuery::test_triangle(std::uint32_t t, const Vec3& centre, double radius, std::vector<ContactBuffer::Hit>& hits) const {
  const TriangleGeometry& g = geometry_[t];
  const double plane_distance = dot(centre - g.a, g.normal);
  if (std::abs(plane_distance) >= radius) return;  // cheap reject: the plane is out of reach
  const ClosestPoint cp = closest_point_on_triangle(centre, g.a, g.b, g.c);
  const double d2 = norm2(centre - cp.point);
  if (d2 >= radius * radius) return;
  hits.push_back({cp.point, d2, t, cp.feature, cp.local});
}

template <typename Visit>
bool MeshQuery::for_each_triangle_near(const Vec3& centre, double reach, Visit&& visit) const {
  if (geometry_.empty() || !(reach > 0.0) || !isfinite(centre)) return false;
  for (int a = 0; a < 3; ++a)
    if (centre[a] + reach < bounds_.lo[a] || centre[a] - reach > bounds_.hi[a]) return false;
  std::array<std::int32_t, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    lo[a] = bin_coordinate(centre[a] - reach, a);
    hi[a] = bin_coordinate(centre[a] + reach, a);
  }
  for (std::int32_t k = lo[2]; k <= hi[2]; ++k)
    for (std::int32_t j = lo[1]; j <= hi[1]; ++j)
      for (std::int32_t i = lo[0]; i <= hi[0]; ++i) {
        const std::size_t b = bin_index(i, j, k);
        for (std::uint32_t s = bin_start_[b]; s < bin_start_[b + 1]; ++s) {
          const std::uint32_t t = bin_triangles_[s];
          // A triangle sits in a box of bins; test it only in the first bin of that box
          // that the query visits, so that it is tested once.
          const auto& f = first_bin_[t];
          if (i != std::max(f[0], lo[0]) || j != std::max(f[1], lo[1]) || k != std::max(f[2], lo[2])) continue;
          visit(t);
        }
      }
  return true;
}

void MeshQuery::find_contacts(const Vec3& centre, double radius, ContactBuffer& out) const {
  out.hits_.clear();
  out.contacts_.clear();
  if (for_each_triangle_near(centre, radius, [&](std::uint32_t t) { test_triangle(t, centre, radius, out.hits_); }))
    resolve_hits(centre, radius, out);
}

double MeshQuery::distance_within(const Vec3& centre, double reach) const {
  double best = reach;
  for_each_triangle_near(centre, reach, [&](std::uint32_t t) {
    const TriangleGeometry& g = geometry_[t];
    if (std::abs(dot(centre - g.a, g.normal)) >= best) return;  // its plane is farther already
    best = std::min(best, norm(centre - closest_point_on_triangle(centre, g.a, g.b, g.c).point));
  });
  return best;
}

double MeshQuery::max_distance_from_line(const Vec3& point, const Vec3& axis) const {
  double far = 0.0;
  for (const TriangleGeometry& g : geometry_)
    for (const Vec3& v : {g.a, g.b, g.c}) {
      const Vec3 rel = v - point;
      far = std::max(far, norm(rel - axis * dot(rel, axis)));
    }
  return far;
}

void MeshQuery::find_contacts_brute_force(const Vec3& centre, double radius, ContactBuffer& out) const {
  out.hits_.clear();
  out.contacts_.clear();
  if (!(radius > 0.0) || !isfinite(centre)) return;
  for (std::size_t t = 0; t < geometry_.size(); ++t) test_triangle(static_cast<std::uint32_t>(t), centre, radius, out.hits_);
  resolve_hits(centre, radius, out);
}

MeshContact MeshQuery::make_contact(const ContactBuffer::Hit& hit, const Vec3& centre) const {
  const TriangleGeometry& g = geometry_[hit.triangle];
  MeshContact c{};
  c.triangle = hit.triangle;
  c.feature = hit.feature;
  c.local = hit.local;
  if (hit.feature == Feature::face) {
    // Project onto the plane: more accurate than the barycentric point for the distance.
    const double s = dot(centre - g.a, g.normal);
    c.point = centre - g.normal * s;
    c.distance = std::abs(s);
    c.normal = s >= 0.0 ? g.normal : -g.normal;
    c.feature_id = hit.triangle;
    return c;
  }
  c.point = hit.point;
  c.distance = std::sqrt(hit.distance2);
  c.normal = c.distance > 0.0 ? (centre - hit.point) / c.distance : g.normal;
  c.feature_id = hit.feature == Feature::edge ? edge_ids_[hit.triangle][hit.local] : corner_ids_[hit.triangle][hit.local];
  return c;
}

bool MeshQuery::is_local_minimum(const ContactBuffer::Hit& hit, const std::vector<ContactBuffer::Hit>& sorted_hits) const {
  if (hit.feature == Feature::face) return true;
  const bool edge = hit.feature == Feature::edge;
  const std::uint32_t id = edge ? edge_ids_[hit.triangle][hit.local] : corner_ids_[hit.triangle][hit.local];
  const std::vector<std::uint32_t>& start = edge ? edge_triangle_start_ : vertex_triangle_start_;
  const std::vector<std::uint32_t>& triangles = edge ? edge_triangles_ : vertex_triangles_;
  for (std::uint32_t s = start[id]; s < start[id + 1]; ++s) {
    // Every triangle containing the feature is within reach (it contains the hit point),
    // so it is among the hits.
    const std::uint32_t t = triangles[s];
    const auto it = std::lower_bound(sorted_hits.begin(), sorted_hits.end(), t,
                                     [](const ContactBuffer::Hit& h, std::uint32_t tri) { return h.triangle < tri; });
    if (it != sorted_hits.end() && it->triangle == t && it->distance2 < hit.distance2) return false;
  }
  return true;
}

void MeshQuery::resolve_hits(const Vec3& centre, double radius, ContactBuffer& out) const {
  auto& hits = out.hits_;
  auto& kept = out.contacts_;
  std::sort(hits.begin(), hits.end(), [](const ContactBuffer::Hit& a, const ContactBuffer::Hit& b) { return a.triangle < b.triangle; });
  // Hits closer than 1e-6 R are one contact: on a flat region a face and an edge hit tie in
  // floating point when their points are within ~sqrt(2 eps d x) of each other (1e-8..1e-7 R).
  const double coincide2 = 1e-12 * radius * radius;  // (1e-6 radius)^2
  auto is_duplicate = [&](const ContactBuffer::Hit& h) {
    const std::uint32_t id = h.feature == Feature::edge     ? edge_ids_[h.triangle][h.local]
                             : h.feature == Feature::vertex ? corner_ids_[h.triangle][h.local]
                                                            : h.triangle;
    return std::any_of(kept.begin(), kept.end(), [&](const MeshContact& c) {
      return (c.feature == h.feature && c.feature_id == id) || norm2(c.point - h.point) <= coincide2;
    });
  };
  for (Feature f : {Feature::face, Feature::edge, Feature::vertex})
    for (const auto& h : hits)
      if (h.feature == f && is_local_minimum(h, hits) && !is_duplicate(h)) kept.push_back(make_contact(h, centre));
}

}  // namespace grancal::mesh
