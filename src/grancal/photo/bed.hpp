#pragma once
// The bed in a photo of the drum: which pixels inside the drum circle are grains.
//  - lighting: front-lit photos show bright grains on a dark interior, backlit ones dark
//    grains on a bright field. The grey image is turned into a signal that is high on the
//    bed (inverted for a dark bed). Automatic choice: the bed lies at the bottom of the drum
//    and not at its top, so whichever of the two sample discs (radius 0.08 R, at 0.8 R
//    below and above the centre along the true vertical, i.e. after --roll) is brighter
//    tells. The two must differ by at least min_contrast of the grey range, else the drum
//    is empty, full or the circle wrong: an error, never a guessed surface.
//  - the signal is smoothed (Gaussian, sigma = smoothing_fraction R) and thresholded by
//    Otsu's method over the interior (OpenCV's THRESH_OTSU), which adapts to exposure;
//    the rim (the outer rim_margin_fraction of the radius) is left out;
//  - cleaning: a morphological opening then closing (disc of open_fraction R) removes glare
//    streaks, noise and gaps between grains; the bed is the connected region holding the
//    bottom sample disc (glare spots and a shaft standing free of it are dropped) and every
//    hole in it that does not reach the empty region at the top is filled.
#include <opencv2/core.hpp>

#include "grancal/photo/drum_circle.hpp"

namespace grancal::photo {

enum class BedLighting { automatic, bright, dark };

const char* to_string(BedLighting lighting);

struct BedSettings {
  BedLighting lighting = BedLighting::automatic;
  double rim_margin_fraction = 0.03;  // of R: the rim band left out
  double smoothing_fraction = 0.008;  // Gaussian sigma of the signal, share of R
  double open_fraction = 0.012;       // morphological structuring disc radius, share of R
  double min_contrast = 0.08;         // bottom vs top of the drum, share of the grey range
  double min_fill = 0.02, max_fill = 0.98;
};

struct BedRegion {
  cv::Mat signal;  // CV_32F, smoothed, high on the bed
  cv::Mat mask;    // CV_8U, 255 on the bed, 0 elsewhere (outside the interior too)
  cv::Mat interior;  // CV_8U, 255 inside R (1 - rim margin)
  BedLighting lighting = BedLighting::bright;  // the one used (never automatic)
  double threshold = 0;   // on the signal
  double contrast = 0;    // |bottom - top| of the signal, share of 255
  double fill_fraction = 0;  // bed pixels over interior pixels
};

// gray: 8-bit, single channel; roll_deg as in SurfaceSettings (surface.hpp). Throws
// grancal::Error for an empty or full drum, or no contrast between bed and empty drum.
BedRegion segment_bed(const cv::Mat& gray, const Circle& drum, double roll_deg, const BedSettings& settings = {});

// Unit vectors of the true horizontal and true up in image coordinates (y down) for a
// camera rolled by roll_deg (a level line shows rising to the right by roll_deg).
cv::Point2d horizontal_in_image(double roll_deg);
cv::Point2d up_in_image(double roll_deg);

}  // namespace grancal::photo
