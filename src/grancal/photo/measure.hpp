#pragma once
// The angle of repose from photos or video frames of a drum:
//   image -> drum circle (drum_circle.hpp, or given) -> bed (bed.hpp) -> surface
//   (surface.hpp) -> analysis::measure_angle (the line fit over the central part, upper and
//   lower angles, curvature: the same definition and fit region as `grancal analyze`) and
//   analysis::chord_angle_deg (GranuDrum's chord at +-D/10).
// A series measures every frame; a frame that fails (no circle, no bed, no surface) is kept
// as skipped with its reason and never enters the means. Statistics of the measured frames:
// mean and sample std, and the standard error of the mean: for photos by block averaging
// (analysis::block_average; independent photos: std / sqrt(n)); for a video's frames as for
// a run's angle series (analysis::window_stats: also from the swings of a slumping bed, and
// the std below 2 complete swings).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "grancal/analysis/angle.hpp"
#include "grancal/photo/bed.hpp"
#include "grancal/photo/drum_circle.hpp"
#include "grancal/photo/inputs.hpp"
#include "grancal/photo/surface.hpp"

namespace grancal::photo {

struct PhotoSettings {
  std::optional<Circle> drum;  // given circle (pixels of the original image); else found
  CircleSettings circle;
  BedSettings bed;
  double roll_deg = 0;  // camera roll: a level line shows rising to the right by roll_deg
  analysis::AngleSettings angle;
  int max_working_px = 1600;  // larger images are measured scaled down to this longer side
};

struct PhotoMeasurement {
  Circle drum;              // pixels of the original image
  bool drum_given = false;  // from PhotoSettings::drum
  double circle_support = 0, circle_rms_px = 0;  // of a found circle
  BedLighting lighting = BedLighting::bright;
  double contrast = 0, fill_fraction = 0;
  analysis::AngleMeasurement angle;  // u, v in pixels of the original image
  double chord_angle_deg = 0;
  std::string high_side;             // "right" or "left" (in the levelled photo)
  analysis::SurfaceProfile surface;  // drum frame, pixels of the original image
  std::vector<cv::Point2d> surface_points;  // image pixels of the original image
  double scale = 1;  // working scale used (working px = scale * original px)
  cv::Mat bed_mask;  // at the working scale, for the overlay
};

// Throws grancal::Error (without the file name: the caller adds it).
PhotoMeasurement measure_photo(const cv::Mat& bgr, const PhotoSettings& settings);

struct FrameResult {
  std::string source;     // the file
  long frame = -1;        // frame index within a video; -1 for a still
  std::optional<PhotoMeasurement> measurement;
  std::string skipped;    // the reason when there is no measurement
};

struct Stat {
  double mean = NAN, std = NAN, stderr_mean = NAN;
  std::size_t frames = 0;
  bool time_series = false;  // video frames: stderr_mean from analysis::window_stats
  std::size_t cycles = 0;    // video frames: complete swings of the series (window_stats)
};

struct PhotoSeries {
  std::vector<FrameResult> frames;
  Stat angle, chord, upper, lower, curvature_normalized, fill;
  std::size_t measured() const { return angle.frames; }
};

// The statistics of measured values: time_series for a video's frames (see above).
Stat stat_of(const std::vector<double>& values, bool time_series = false);

// Measures the stills (already expanded) and then the video's frames. A still that cannot be
// read (not an image, a truncated JPEG) is a skipped frame like one without a surface.
// keep_masks keeps the first measured frame's bed mask (for an overlay). Throws grancal::Error when the
// video cannot be opened or decoded, or when no frame gives a surface (listing every reason).
PhotoSeries measure_photos(const std::vector<std::filesystem::path>& stills, const std::filesystem::path& video,
                           const PhotoSettings& settings, const VideoSettings& video_settings = {},
                           bool keep_masks = false);

}  // namespace grancal::photo
