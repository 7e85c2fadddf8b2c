#pragma once
// A campaign [[condition]] whose angle comes from photos of the real drum:
//   [[condition]]
//   rpm = 30
//   photos = "photos/30rpm/*.jpg"   # or video = "photos/30rpm.mp4"
//   photo_systematic_deg = 0.5      # stated per-photo systematic (camera level, lens, ...)
// The frames are measured as `grancal photo` does (automatic circle and lighting); the
// condition's angle_deg is their mean and its uncertainty_deg is
// sqrt(stderr^2 + photo_systematic_deg^2), stderr the frame-to-frame standard error of
// the mean. At least two frames must give a surface. The record of which photo gave which
// value goes to calibration.json (report.cpp).
#include <filesystem>

#include "grancal/campaign/campaign_spec.hpp"
#include "grancal/core/error.hpp"

namespace grancal::campaign {

// Fills c.angle_deg, c.uncertainty_deg and c.photos->{stderr_deg, record}. Throws
// grancal::InputError at `where` when the photos cannot be read or give fewer than two
// measured frames.
void measure_condition_photos(Condition& c, const std::filesystem::path& campaign_dir, const SourceLocation& where);

}  // namespace grancal::campaign
