#pragma once
// The overlay: the user's proof that the measurement looked at the right thing. On the
// photo (at the working scale): the bed region tinted blue, the drum circle in green, the
// surface points in yellow (those inside the fit region) and grey (left out at the walls),
// the fitted line over the fit region in red, the chord ends at +-D/10 in magenta, and the
// angle, chord angle and fill fraction written at the top left.
#include <filesystem>

#include <opencv2/core.hpp>

#include "grancal/photo/measure.hpp"

namespace grancal::photo {

cv::Mat render_overlay(const cv::Mat& bgr, const PhotoMeasurement& m, double roll_deg);

// Writes the overlay as PNG, atomically. Throws grancal::Error naming the path.
void write_overlay_png(const std::filesystem::path& path, const cv::Mat& bgr, const PhotoMeasurement& m, double roll_deg);

}  // namespace grancal::photo
