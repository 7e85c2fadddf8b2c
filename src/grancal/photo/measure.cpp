#include "grancal/photo/measure.hpp"

#include <cmath>
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "grancal/analysis/chord_angle.hpp"
#include "grancal/analysis/statistics.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"

namespace grancal::photo {

namespace {

Circle scaled(const Circle& c, double s) { return {c.x * s, c.y * s, c.r * s}; }

void check_settings(const PhotoSettings& s) {
  if (!std::isfinite(s.roll_deg) || std::abs(s.roll_deg) > 45) throw ParameterError("roll", s.roll_deg, "degrees in [-45, 45]");
  if (s.drum) {
    require_positive("drum radius (px)", s.drum->r);
    if (!std::isfinite(s.drum->x) || !std::isfinite(s.drum->y)) throw ParameterError("drum centre", "must be finite");
  }
  if (s.max_working_px < 200) throw ParameterError("max_working_px", s.max_working_px, ">= 200");
}

}  // namespace

PhotoMeasurement measure_photo(const cv::Mat& bgr, const PhotoSettings& s) {
  check_settings(s);
  if (bgr.empty() || bgr.depth() != CV_8U) throw Error("an 8-bit image is expected");
  cv::Mat gray;
  if (bgr.channels() == 3) cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  else if (bgr.channels() == 1) gray = bgr;
  else throw Error(fmt::format("an image with {} channels: grey or colour expected", bgr.channels()));

  PhotoMeasurement m;
  m.scale = std::min(1.0, s.max_working_px / static_cast<double>(std::max(gray.cols, gray.rows)));
  if (m.scale < 1.0) cv::resize(gray, gray, cv::Size(), m.scale, m.scale, cv::INTER_AREA);

  Circle drum;
  if (s.drum) {
    drum = scaled(*s.drum, m.scale);
    m.drum_given = true;
    if (drum.x + drum.r < 0 || drum.y + drum.r < 0 || drum.x - drum.r > gray.cols || drum.y - drum.r > gray.rows)
      throw Error("the given drum circle lies outside the image");
  } else {
    const CircleFit fit = find_drum_circle(gray, s.circle);
    drum = fit.circle;
    m.circle_support = fit.support;
    m.circle_rms_px = fit.rms_px / m.scale;
  }
  m.drum = scaled(drum, 1 / m.scale);

  const BedRegion bed = segment_bed(gray, drum, s.roll_deg, s.bed);
  m.lighting = bed.lighting;
  m.contrast = bed.contrast;
  m.fill_fraction = bed.fill_fraction;
  const double sigma = std::max(0.8, s.bed.smoothing_fraction * drum.r);
  const PhotoSurface surface = extract_surface(bed, drum, s.roll_deg, s.bed.rim_margin_fraction, sigma);

  // Back to the original image's pixels so that every reported length is in them.
  m.surface = surface.profile;
  for (double& u : m.surface.u) u /= m.scale;
  for (double& v : m.surface.v) v /= m.scale;
  for (const cv::Point2d& p : surface.image_points) m.surface_points.push_back(p / m.scale);
  m.angle = analysis::measure_angle(m.surface, m.drum.r, s.angle);
  m.chord_angle_deg = analysis::chord_angle_deg(m.surface, m.drum.r);
  m.high_side = m.angle.high_side > 0 ? "right" : "left";
  m.bed_mask = bed.mask;
  return m;
}

// Photos: independent, block averaging (std / sqrt(n) when they are). Video frames: a time
// series of a bed that may slump, the run's own statistic (analysis::window_stats: the larger
// of block averaging's error and that of the series' complete swings; below 2 swings, the
// std), so that a clip of one or two avalanches does not claim the precision of many.
Stat stat_of(const std::vector<double>& values, bool time_series) {
  Stat s;
  if (values.empty()) return s;
  const analysis::SeriesStats b = time_series ? analysis::window_stats(values) : analysis::block_average(values);
  s.mean = b.mean;
  s.std = b.std;
  s.stderr_mean = b.stderr_mean;
  s.frames = b.samples;
  s.cycles = b.cycles;
  s.time_series = time_series;
  return s;
}

PhotoSeries measure_photos(const std::vector<std::filesystem::path>& stills, const std::filesystem::path& video,
                           const PhotoSettings& settings, const VideoSettings& video_settings, bool keep_masks) {
  check_settings(settings);
  PhotoSeries out;
  bool kept_mask = false;
  auto measure = [&](const std::string& source, long frame, const cv::Mat& image) {
    FrameResult r;
    r.source = source;
    r.frame = frame;
    try {
      r.measurement = measure_photo(image, settings);
      if (!keep_masks || kept_mask) r.measurement->bed_mask.release();
      kept_mask = kept_mask || keep_masks;
    } catch (const ParameterError&) {
      throw;
    } catch (const Error& e) {
      r.skipped = e.what();
      log::warn("{}{}: skipped: {}", source, frame >= 0 ? fmt::format(" frame {}", frame) : std::string(), r.skipped);
    }
    out.frames.push_back(std::move(r));
  };
  for (const auto& f : stills) {
    cv::Mat image;
    try {
      image = read_image(f);
    } catch (const Error& e) {  // reported as a skipped frame; read_image names the file
      out.frames.push_back({f.string(), -1, std::nullopt, e.what()});
      log::warn("skipped: {}", e.what());
      continue;
    }
    measure(f.string(), -1, image);
  }
  if (!video.empty())
    read_video(video, video_settings,
               [&](std::size_t index, const cv::Mat& bgr) { measure(video.string(), static_cast<long>(index), bgr); });

  std::vector<double> angle, chord, upper, lower, curvature, fill;
  for (const FrameResult& r : out.frames) {
    if (!r.measurement) continue;
    const PhotoMeasurement& m = *r.measurement;
    angle.push_back(m.angle.angle_deg);
    chord.push_back(m.chord_angle_deg);
    upper.push_back(m.angle.upper_deg);
    lower.push_back(m.angle.lower_deg);
    curvature.push_back(m.angle.curvature_normalized);
    fill.push_back(m.fill_fraction);
  }
  if (angle.empty()) {
    std::string why;
    for (const FrameResult& r : out.frames)
      why += fmt::format("\n  {}{}: {}", r.source, r.frame >= 0 ? fmt::format(" frame {}", r.frame) : std::string(), r.skipped);
    throw Error(fmt::format("no frame of {} gave a surface:{}", out.frames.size(), why));
  }
  const bool time_series = !video.empty();  // a video's frames (after any stills) are in time order
  out.angle = stat_of(angle, time_series);
  out.chord = stat_of(chord, time_series);
  out.upper = stat_of(upper, time_series);
  out.lower = stat_of(lower, time_series);
  out.curvature_normalized = stat_of(curvature, time_series);
  out.fill = stat_of(fill, time_series);
  return out;
}

}  // namespace grancal::photo
