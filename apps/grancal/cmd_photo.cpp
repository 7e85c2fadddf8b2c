// `grancal photo IMAGE... [--video FILE]`: the angle of repose from photographs or a video
// of a real drum, with the same definition and fit region as `grancal analyze`
// (docs/PHOTOS.md).
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <string>
#include <vector>

#include "commands.hpp"
#include "grancal/analysis/angle.hpp"
#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"
#include "grancal/photo/json.hpp"
#include "grancal/photo/measure.hpp"
#include "grancal/photo/overlay.hpp"

namespace grancal::cli {

namespace {

struct PhotoOptions {
  std::vector<std::string> images;
  std::string video, overlay, center, bed = "auto";
  double radius = 0, roll = 0, exclude_wall_fraction = 0.15;
  std::size_t stride = 1, max_frames = 0;
  bool json = false;
};

photo::Circle parse_circle(const PhotoOptions& o) {
  double x = 0, y = 0;
  char comma = 0;
  int consumed = 0;
  if (std::sscanf(o.center.c_str(), "%lf %c %lf%n", &x, &comma, &y, &consumed) != 3 || comma != ',' ||
      static_cast<std::size_t>(consumed) != o.center.size())
    throw ParameterError("--drum-center", "'" + o.center + "' is not X,Y (two numbers in pixels)");
  if (!(o.radius > 0)) throw ParameterError("--drum-radius", "is required with --drum-center (pixels, > 0)");
  return {x, y, o.radius};
}

photo::PhotoSettings settings_of(const PhotoOptions& o) {
  photo::PhotoSettings s;
  if (!o.center.empty()) s.drum = parse_circle(o);
  else if (o.radius > 0) throw ParameterError("--drum-center", "is required with --drum-radius");
  if (o.bed == "bright") s.bed.lighting = photo::BedLighting::bright;
  else if (o.bed == "dark") s.bed.lighting = photo::BedLighting::dark;
  else if (o.bed != "auto") throw ParameterError("--bed", "'" + o.bed + "' is not one of bright, dark, auto");
  s.roll_deg = o.roll;
  // checked here, not per frame: with a bad value every frame would fail for the same reason
  if (!analysis::valid_exclude_wall_fraction(o.exclude_wall_fraction))
    throw ParameterError("--exclude-wall-fraction", o.exclude_wall_fraction, "a share in [0, 0.45] at each wall");
  s.angle.exclude_wall_fraction = o.exclude_wall_fraction;
  return s;
}

std::string where(const photo::FrameResult& r) {
  return r.frame >= 0 ? fmt::format("{} frame {}", r.source, r.frame) : r.source;
}

void print_text(const photo::PhotoSeries& s) {
  for (const photo::FrameResult& r : s.frames) {
    if (!r.measurement) {
      fmt::print("{}: skipped: {}\n", where(r), r.skipped);
      continue;
    }
    const photo::PhotoMeasurement& m = *r.measurement;
    fmt::print("{}: angle {:.2f} deg, chord {:.2f} deg, upper {:.2f}, lower {:.2f}, high side {}, fill {:.1f}%, drum ({:.1f}, "
               "{:.1f}) r {:.1f} px{}, bed {}\n",
               where(r), m.angle.angle_deg, m.chord_angle_deg, m.angle.upper_deg, m.angle.lower_deg, m.high_side,
               100 * m.fill_fraction, m.drum.x, m.drum.y, m.drum.r, m.drum_given ? " (given)" : "", photo::to_string(m.lighting));
  }
  fmt::print("angle: {:.2f} +- {:.2f} deg (std {:.2f} deg, {} of {} frames)\n", s.angle.mean, s.angle.stderr_mean, s.angle.std,
             s.angle.frames, s.frames.size());
  fmt::print("chord angle (+-D/10): {:.2f} +- {:.2f} deg; upper {:.2f} deg, lower {:.2f} deg; curvature x R {:.3f}; fill "
             "{:.1f}%\n",
             s.chord.mean, s.chord.stderr_mean, s.upper.mean, s.lower.mean, s.curvature_normalized.mean, 100 * s.fill.mean);
}

void run(const PhotoOptions& o) {
  if (o.images.empty() && o.video.empty()) throw ParameterError("photo", "give at least one IMAGE or --video FILE");
  const photo::PhotoSettings settings = settings_of(o);
  const std::vector<std::filesystem::path> stills = photo::expand_patterns(o.images);
  photo::VideoSettings vs;
  vs.stride = o.stride;
  vs.max_frames = o.max_frames;
  const photo::PhotoSeries series = photo::measure_photos(stills, o.video, settings, vs, !o.overlay.empty());
  if (!o.overlay.empty()) {  // of the first measured frame
    for (const photo::FrameResult& r : series.frames) {
      if (!r.measurement) continue;
      cv::Mat image;
      if (r.frame < 0) {
        image = photo::read_image(r.source);
      } else {
        photo::VideoSettings one;
        one.max_frames = static_cast<std::size_t>(r.frame) + 1;
        photo::read_video(r.source, one, [&](std::size_t i, const cv::Mat& bgr) {
          if (static_cast<long>(i) == r.frame) image = bgr.clone();
        });
      }
      photo::write_overlay_png(o.overlay, image, *r.measurement, settings.roll_deg);
      log::info("wrote the overlay of {} to {}", where(r), o.overlay);
      break;
    }
  }
  if (o.json) fmt::print("{}\n", photo::to_json(series).dump(2));
  else print_text(series);
}

}  // namespace

void add_photo_command(CLI::App& app) {
  auto opts = std::make_shared<PhotoOptions>();
  CLI::App* cmd = app.add_subcommand(
      "photo", "Angle of repose from photographs or a video of a real drum (same definition as `analyze`; docs/PHOTOS.md)");
  cmd->add_option("images", opts->images, "JPEG, PNG, BMP or TIFF photos, or quoted glob patterns ('frames/*.jpg')");
  cmd->add_option("--video", opts->video, "a video whose frames to measure");
  cmd->add_option("--stride", opts->stride, "use every N-th video frame")->check(CLI::PositiveNumber);
  cmd->add_option("--max-frames", opts->max_frames, "measure at most this many video frames (0 = all)");
  cmd->add_flag("--json", opts->json, "print the measurement as JSON (layout in docs/PHOTOS.md)");
  cmd->add_option("--overlay", opts->overlay, "write the first measured frame with circle, bed, surface and fit as PNG");
  cmd->add_option("--drum-center", opts->center, "drum centre X,Y in pixels (with --drum-radius; else found)");
  cmd->add_option("--drum-radius", opts->radius, "drum interior radius in pixels");
  cmd->add_option("--bed", opts->bed, "bright (front-lit grains), dark (backlit silhouettes) or auto")
      ->check(CLI::IsMember({"bright", "dark", "auto"}));
  cmd->add_option("--roll", opts->roll, "camera roll in degrees: a level line shows rising to the right by this much");
  cmd->add_option("--exclude-wall-fraction", opts->exclude_wall_fraction,
                  "share of the surface's chord left out at each wall (as analyze's)");
  cmd->callback([opts] { run(*opts); });
}

}  // namespace grancal::cli
