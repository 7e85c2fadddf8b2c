#pragma once
// The drum's circle in a photo: the inner edge of its rim, i.e. the boundary of the
// interior the bed can occupy.
//  1. candidates from OpenCV's HoughCircles (gradient method) on the smoothed grey image,
//     radii from min_radius_fraction to max_radius_fraction of the image's shorter side;
//  2. each candidate's radial edge profile: the mean over 360 rays of |dI/drho| for rho in
//     [0.6 r, 1.15 r]; the drum is the innermost sharp circular edge of the best candidate
//     (a peak at least half the profile's maximum and standing out of the profile's median
//     by a factor min_peak_contrast), so that of a rim's inner and outer edges the inner one
//     is taken;
//  3. refinement: on each ray the strongest edge within +-4 px of that radius (sub-pixel by a
//     parabola through the peak) where it is at least half the profile's peak, a
//     least-squares circle (Kasa) through them, refitted after dropping rays whose edge lies
//     more than 4, then 2, then 1.5 px off the circle.
// Rays across the bed, where grains meet the rim, may show no edge; at least
// min_support of the rays must.
#include <opencv2/core.hpp>

namespace grancal::photo {

struct Circle {
  double x = 0, y = 0, r = 0;  // pixels, (0, 0) at the top-left corner, y down
};

struct CircleSettings {
  double min_radius_fraction = 0.15;  // of the image's shorter side
  double max_radius_fraction = 0.52;
  double min_support = 0.35;          // share of rays on which the circle's edge is found
  double min_peak_contrast = 2.5;     // edge peak over the profile's median
};

struct CircleFit {
  Circle circle;
  double support = 0;   // share of rays that found the edge
  double rms_px = 0;    // rms distance of the edge points to the circle
};

// gray: 8-bit single channel. Throws grancal::Error when no drum circle is found.
CircleFit find_drum_circle(const cv::Mat& gray, const CircleSettings& settings = {});

}  // namespace grancal::photo
