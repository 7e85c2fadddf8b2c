#pragma once
// The bed's inclination from its free surface profile (free_surface.hpp).
//  - angle: least-squares line v = a + b u over the central part of the surface: the chord
//    that the fitted line cuts from the drum circle u^2 + v^2 = R^2 (u, v about the axis),
//    less exclude_wall_fraction of the chord's length at EACH end (and never beyond the
//    measured surface). The part and the line are found together: a first fit over the
//    measured surface's extent less that fraction, then refits on the chord's central part
//    until it holds the same points. Tied to the drum and not to where a method stops seeing
//    the surface near the walls, the part is the same for a simulation's grid and a photo's
//    pixels (and a bed that climbs the wall at its high end adds no points at the wall).
//    angle = atan|b|, reported positive, with high_side = sign(b) (+1: high at +u).
//  - upper / lower angles: the same fit on the upper and lower thirds of that central
//    part; upper_lower_mean_deg is their mean (what the thesis, after Xu et al. 2010, calls
//    the dynamic angle; grancal's headline is the line-fit angle, docs/MEASUREMENT.md).
//  - s_shape_deg: middle-third angle minus upper_lower_mean_deg (> 0 for an S or
//    kidney-shaped surface that is steepest in the middle).
//  - curvature: from the quadratic fit v = c0 + c1 u + c2 u^2 over the central part,
//    kappa = 2 c2 / (1 + c1^2)^(3/2) at its midpoint (1/m; > 0 concave up), and
//    curvature_normalized = kappa * R_drum.
#include <cstddef>

#include "grancal/analysis/free_surface.hpp"

namespace grancal::analysis {

// At most this share of the chord is left out at each wall (a tenth of it is still fitted).
inline constexpr double max_exclude_wall_fraction = 0.45;

struct AngleSettings {
  double exclude_wall_fraction = 0.15;  // share of the chord's length left out at each wall, [0, max_exclude_wall_fraction]
};

// Whether f is a valid AngleSettings::exclude_wall_fraction (finite, in [0, max_exclude_wall_fraction]).
inline bool valid_exclude_wall_fraction(double f) { return f >= 0.0 && f <= max_exclude_wall_fraction; }

struct LineFit {
  double intercept = 0, slope = 0;  // v = intercept + slope * u
  double rms = 0;                   // rms vertical residual (m)
  std::size_t points = 0;
};

struct AngleMeasurement {
  double angle_deg = 0;
  int high_side = 0;  // +1: surface higher at +u (frame.horizontal()), -1: at -u
  double upper_deg = 0, lower_deg = 0, middle_deg = 0, upper_lower_mean_deg = 0, s_shape_deg = 0;
  double curvature = 0, curvature_normalized = 0;
  LineFit fit;
  double u_from = 0, u_to = 0;  // the central part used for the fit (m)
};

// Least-squares line through (u, v) points with u in [u_from, u_to]; throws
// grancal::Error with fewer than `min_points` points.
LineFit fit_line(const SurfaceProfile& profile, double u_from, double u_to, std::size_t min_points = 3);

// Throws grancal::Error if the central part holds fewer than 3 surface points (6 for the
// thirds: those angles are then copies of the main angle, see the comment in angle.cpp),
// and ParameterError for a drum_radius that is not > 0.
AngleMeasurement measure_angle(const SurfaceProfile& profile, double drum_radius, const AngleSettings& settings = {});

}  // namespace grancal::analysis
