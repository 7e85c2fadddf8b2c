#pragma once
// Triangulated rotating drum: a cylinder of diameter D and depth L whose axis passes
// through the origin along x, y or z, its depth centred on 0, with end discs at
// -L/2 (the front) and +L/2 (the back), like the seed thesis's Drum.stl and Glass.stl.
//
// Meshing (as in shared/liggghts-sugar-drum/make_meshes.py): the side is split into
// axial rings, the discs are polar grids (a fan in the innermost ring, quads split into
// two triangles outside); rim points of the side and the discs come from the same formula,
// so the shared edges match exactly. All facet normals point INTO the drum (towards the
// particles): towards the axis on the side, along -axis on the back disc, +axis on the front.
#include <optional>

#include "grancal/mesh/triangle_mesh.hpp"

namespace grancal::mesh {

enum class Axis { x, y, z };

struct DrumSpec {
  double diameter = 0.0;  // [m], of the circle through the polygon's corners
  double depth = 0.0;     // [m]
  Axis axis = Axis::y;
  int segments = 0;          // around the circumference; 0 = default_drum_segments()
  int axial_divisions = 0;   // rings along the side; 0 = about one segment length each
  int radial_rings = 0;      // rings on each disc; 0 = about one segment length each
};

// Smallest multiple of 4 with cos(pi / N) >= 0.999, i.e. the polygon's inscribed radius
// R cos(pi / N) within 0.1% of R: N = 72.
int default_drum_segments();

struct DrumMeshes {
  TriangleSoup shell;  // side + back disc (+ front disc when closed)
  TriangleSoup front;  // the front plate when open at the front; empty otherwise
};

// Throws ParameterError for a non-positive size or fewer than 3 segments.
DrumMeshes make_drum(const DrumSpec& spec, bool open_front);

TriangleSoup drum_side(const DrumSpec& spec);
// The disc at +L/2 (back, normal -axis) or -L/2 (front, normal +axis).
TriangleSoup drum_disc(const DrumSpec& spec, bool back);

}  // namespace grancal::mesh
