#pragma once
// The bed's free surface in the drum's cross-section, from a grid of local solid fraction
// rather than from the highest particles, so that single airborne particles and the thin
// layers that end-wall friction drags up do not move it.
//
// Method: particles inside the drum and away from the end walls (by
// end_wall_exclusion_diameters) deposit their volume 4/3 pi r^3 onto the nodes of a square
// grid of spacing h = cell_size_diameters * d_mean in (u, v), with bilinear (cloud-in-cell)
// weights. The node's solid fraction is phi = sum(V w) / (h^2 L_used). The bulk fraction
// phi_bulk is the median over the dense nodes; in every grid column the surface is where
// phi, scanned downwards, first falls below threshold_fraction * phi_bulk above two dense
// nodes, located by linear interpolation between nodes. A one-particle cloud cannot reach
// the threshold: one sphere adds at most (pi/6) d^3 / (h^2 L) to a node. A snapshot whose
// phi_bulk is below min_bulk_fraction (all particles airborne) is an error. With
// front_layer_diameters > 0 only the layer at the front end wall is used (the layer at the plate;
// a photo through the plate sees the top of the grains over the whole depth, docs/PHOTOS.md).
#include <cstddef>
#include <vector>

#include "grancal/analysis/drum_frame.hpp"
#include "grancal/io/snapshot.hpp"

namespace grancal::analysis {

struct SurfaceSettings {
  double cell_size_diameters = 1.0;        // grid spacing h / mean particle diameter
  double threshold_fraction = 0.5;         // surface at this share of the bulk solid fraction
  double end_wall_exclusion_diameters = 2.0;  // particles this close to an end wall are ignored
  double min_bulk_fraction = 0.1;  // a bed looser than this (a dilute cloud) is no bed: error
  // > 0: only the particles within this many mean diameters of the front end wall (-axis,
  // the side snapshot.png and a camera through the front plate look from), without the end
  // wall exclusion: the layer at the plate. 0: the whole depth less the exclusions.
  double front_layer_diameters = 0.0;
};

struct SurfaceProfile {
  std::vector<double> u, v;  // surface points, u ascending (m, drum frame)
  double cell_size = 0;      // h (m)
  double mean_diameter = 0;  // m, of the particles used
  double bulk_fraction = 0;  // phi_bulk
  std::size_t particles_used = 0;
  double axial_from = 0, axial_to = 0;  // axial range of the particles used (m)
};

// Throws grancal::Error for an empty snapshot, for a drum that contains no particle and
// for a snapshot without a dense bed (every particle airborne).
SurfaceProfile measure_free_surface(const io::Snapshot& snapshot, const DrumFrame& frame,
                                    const SurfaceSettings& settings = {});

// The particles of `snapshot` within `diameters` mean diameters of the front end wall (the
// layer that front_layer_diameters measures), e.g. to draw only that layer.
io::Snapshot front_layer_of(const io::Snapshot& snapshot, const DrumFrame& frame, double diameters);

// Height of the surface at u by linear interpolation between profile points (clamped).
double surface_height(const SurfaceProfile& profile, double u);

}  // namespace grancal::analysis
