#pragma once
// The free surface in a photo, as analysis/ expects it (free_surface.hpp's SurfaceProfile),
// so that the angle, its fit region, the upper/lower angles and the curvature come from
// analysis::measure_angle exactly as for a simulation.
//  - the drum frame of the photo: u along the true horizontal (image right when the camera
//    is level), v along the true vertical (up), both in pixels from the drum centre; a
//    rolled camera (roll_deg: a level line shows rising to the right by that much) is
//    corrected by turning these axes, not the image;
//  - one column per pixel of u: scanned downwards along v from the top of the interior, the
//    surface is the first bed pixel of the mask (bed.hpp), located to a fraction of a pixel
//    as the steepest rise of the smoothed signal within +-3 sigma of it (a parabola through
//    the peak); a column whose first sample is already bed (the bed reaches the wall there,
//    beyond the high end of a steep or deep bed) or whose point lies within 2 px of the
//    interior's edge holds no surface point. (analysis/free_surface.cpp does keep such
//    wall-bounded columns, their topmost dense node lying at the wall; see docs/PHOTOS.md.)
#include <vector>

#include <opencv2/core.hpp>

#include "grancal/analysis/free_surface.hpp"
#include "grancal/photo/bed.hpp"
#include "grancal/photo/drum_circle.hpp"

namespace grancal::photo {

struct PhotoSurface {
  analysis::SurfaceProfile profile;   // u ascending, pixels, drum-centred, v up
  std::vector<cv::Point2d> image_points;  // the same points in image pixels
};

// Throws grancal::Error when fewer than min_points columns hold a surface point.
PhotoSurface extract_surface(const BedRegion& bed, const Circle& drum, double roll_deg, double rim_margin_fraction,
                             double smoothing_sigma_px, std::size_t min_points = 20);

// Image position of drum-frame point (u, v).
cv::Point2d image_point(const Circle& drum, double roll_deg, double u, double v);

}  // namespace grancal::photo
