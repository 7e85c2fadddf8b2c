#include "grancal/mesh/drum_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::mesh {

namespace {

// Right-handed frame (u, v, a) with a the drum axis: u x v = a.
struct Frame {
  Vec3 u, v, a;
};

Frame frame_of(Axis axis) {
  switch (axis) {
    case Axis::x: return {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
    case Axis::y: return {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
    case Axis::z: break;
  }
  return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
}

struct Resolved {
  Frame frame;
  double radius, half_depth;
  int segments, axial, rings;
};

int about_one_segment(double length, double segment_length) {
  const double n = length / segment_length;
  if (!(n < 1e7)) throw ParameterError("drum mesh", fmt::format("{:.3g} subdivisions of one segment length; at most 1e7", n));
  return std::max(1, static_cast<int>(std::lround(n)));
}

Resolved resolve(const DrumSpec& s) {
  require_positive("drum diameter", s.diameter);
  require_positive("drum depth", s.depth);
  Resolved r{frame_of(s.axis), 0.5 * s.diameter, 0.5 * s.depth, s.segments, s.axial_divisions, s.radial_rings};
  if (r.segments == 0) r.segments = default_drum_segments();
  if (r.segments < 3) throw ParameterError("drum segments", r.segments, "at least 3");
  if (r.axial < 0 || r.rings < 0) throw ParameterError("drum subdivisions", "must be >= 0 (0 = automatic)");
  const double segment_length = 2.0 * pi * r.radius / r.segments;
  if (r.axial == 0) r.axial = about_one_segment(s.depth, segment_length);
  if (r.rings == 0) r.rings = about_one_segment(r.radius, segment_length);
  // triangles: 2 segments (axial + 2 rings); bound it before anything is allocated
  const double triangles = 2.0 * r.segments * (static_cast<double>(r.axial) + 2.0 * r.rings);
  if (!(triangles <= 2e7))
    throw ParameterError("drum mesh", fmt::format("{} segments, {} axial divisions and {} rings make {:.3g} triangles; at "
                                                  "most 2e7", r.segments, r.axial, r.rings, triangles));
  return r;
}

// Point k (periodic) of the circle of radius r at axial height h. Both the side and the
// discs use this, so rim points are bit-identical.
Vec3 ring_point(const Resolved& d, double r, int k, double h) {
  if (r == 0.0) return d.frame.a * h;
  const double theta = 2.0 * pi * (k % d.segments) / d.segments;
  return d.frame.u * (r * std::cos(theta)) + d.frame.v * (r * std::sin(theta)) + d.frame.a * h;
}

// Fraction i / n of [lo, hi], with both ends exact.
double subdivide(double lo, double hi, int i, int n) {
  if (i == 0) return lo;
  if (i == n) return hi;
  return lo + (hi - lo) * i / n;
}

}  // namespace

int default_drum_segments() {
  int n = 4;
  while (std::cos(pi / n) < 0.999) n += 4;
  return n;
}

TriangleSoup drum_side(const DrumSpec& spec) {
  const Resolved d = resolve(spec);
  TriangleSoup tris;
  tris.reserve(static_cast<std::size_t>(2 * d.segments * d.axial));
  for (int j = 0; j < d.axial; ++j) {
    const double h0 = subdivide(-d.half_depth, d.half_depth, j, d.axial);
    const double h1 = subdivide(-d.half_depth, d.half_depth, j + 1, d.axial);
    for (int k = 0; k < d.segments; ++k) {
      const Vec3 a = ring_point(d, d.radius, k, h0), b = ring_point(d, d.radius, k + 1, h0);
      const Vec3 c = ring_point(d, d.radius, k, h1), e = ring_point(d, d.radius, k + 1, h1);
      // (b - a) runs along +theta, (c - a) along +axis; theta x axis points outwards,
      // so these orders give normals towards the axis.
      tris.push_back({a, e, b});
      tris.push_back({a, c, e});
    }
  }
  return tris;
}

TriangleSoup drum_disc(const DrumSpec& spec, bool back) {
  const Resolved d = resolve(spec);
  const double h = back ? d.half_depth : -d.half_depth;
  TriangleSoup tris;
  tris.reserve(static_cast<std::size_t>(d.segments * (2 * d.rings - 1)));
  // Orders below give normals along +axis (u x v = a); the back disc is flipped to -axis.
  auto add = [&](const Vec3& p, const Vec3& q, const Vec3& r) {
    if (back)
      tris.push_back({p, r, q});
    else
      tris.push_back({p, q, r});
  };
  for (int i = 0; i < d.rings; ++i) {
    const double r0 = subdivide(0.0, d.radius, i, d.rings), r1 = subdivide(0.0, d.radius, i + 1, d.rings);
    for (int k = 0; k < d.segments; ++k) {
      const Vec3 p00 = ring_point(d, r0, k, h), p01 = ring_point(d, r0, k + 1, h);
      const Vec3 p10 = ring_point(d, r1, k, h), p11 = ring_point(d, r1, k + 1, h);
      add(p00, p10, p11);
      if (i > 0) add(p00, p11, p01);
    }
  }
  return tris;
}

DrumMeshes make_drum(const DrumSpec& spec, bool open_front) {
  DrumMeshes m;
  m.shell = drum_side(spec);
  const TriangleSoup back = drum_disc(spec, true);
  m.shell.insert(m.shell.end(), back.begin(), back.end());
  TriangleSoup front = drum_disc(spec, false);
  if (open_front)
    m.front = std::move(front);
  else
    m.shell.insert(m.shell.end(), front.begin(), front.end());
  return m;
}

}  // namespace grancal::mesh
