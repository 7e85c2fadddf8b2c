#include "grancal/photo/overlay.hpp"

#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "grancal/photo/measure.hpp"
#include "rendered_photo.hpp"

namespace grancal::photo {
namespace {

namespace fs = std::filesystem;

testing::PhotoScene example_scene() {
  testing::PhotoScene s;
  s.width = 520, s.height = 400, s.cx = 268, s.cy = 204, s.R = 160, s.grain_radius = 1.6;
  s.noise_sigma = 2.5;  // a small PNG for docs/photos
  s.surface = testing::plane_surface(32, s.R, 0.25);
  s.seed = 11;
  return s;
}

// The overlay is the photo with the measurement drawn on it: the fitted line (pure red,
// which the photo does not contain) runs along the surface, through the surface height at
// the drum centre, and the bed is tinted. With GRANCAL_PHOTO_EXAMPLE_DIR set, the photo and
// its overlay are written there (docs/photos/ holds them for docs/PHOTOS.md).
TEST(Overlay, ShowsTheFitAlongTheSurface) {
  const cv::Mat photo = testing::render_photo(example_scene());
  PhotoSettings settings;
  const PhotoMeasurement m = [&] {
    return measure_photo(photo, settings);
  }();
  const cv::Mat out = render_overlay(photo, m, 0);
  ASSERT_EQ(out.size(), photo.size());
  // the red line's pixels at the drum centre's column, near the fitted height there
  const double v0 = m.angle.fit.intercept;
  const int x = static_cast<int>(m.drum.x), y = static_cast<int>(m.drum.y - v0);
  int red = 0;
  for (int dy = -3; dy <= 3; ++dy) {
    const cv::Vec3b p = out.at<cv::Vec3b>(y + dy, x);
    if (p[2] > 200 && p[1] < 60 && p[0] < 60) ++red;
  }
  EXPECT_GT(red, 0) << "no fitted line drawn at (" << x << ", " << y << ")";
  // the bed is tinted towards blue: the bottom of the drum is bluer than in the photo
  const cv::Point bottom(static_cast<int>(m.drum.x), static_cast<int>(m.drum.y + 0.8 * m.drum.r));
  EXPECT_GT(static_cast<int>(out.at<cv::Vec3b>(bottom)[0]) - out.at<cv::Vec3b>(bottom)[2],
            static_cast<int>(photo.at<cv::Vec3b>(bottom)[0]) - photo.at<cv::Vec3b>(bottom)[2]);

  const fs::path tmp = fs::temp_directory_path() / ("grancal_overlay_" + std::to_string(::getpid()) + ".png");
  write_overlay_png(tmp, photo, m, 0);
  EXPECT_EQ(cv::imread(tmp.string()).size(), photo.size());
  fs::remove(tmp);
  if (const char* dir = std::getenv("GRANCAL_PHOTO_EXAMPLE_DIR")) {
    cv::imwrite((fs::path(dir) / "example_front.jpg").string(), photo, {cv::IMWRITE_JPEG_QUALITY, 90});
    write_overlay_png(fs::path(dir) / "example_overlay.png", photo, m, 0);
  }
}

}  // namespace
}  // namespace grancal::photo
