// measure_photos over frame sequences, and the frames that fail.
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <unistd.h>

#include "grancal/core/error.hpp"
#include "grancal/photo/json.hpp"
#include "grancal/photo/measure.hpp"
#include "rendered_photo.hpp"

namespace grancal::photo {
namespace {

namespace fs = std::filesystem;
using testing::PhotoScene;

struct TempDir {
  fs::path path;
  TempDir()
      : path(fs::temp_directory_path() / ("grancal_photo_series_" + std::to_string(::getpid()) + "_" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

PhotoScene scene(double angle, std::uint64_t seed) {
  PhotoScene s;
  s.width = 480, s.height = 360, s.cx = 240, s.cy = 180, s.R = 150, s.grain_radius = 1.2;
  s.surface = testing::plane_surface(angle, s.R);
  s.seed = seed;
  return s;
}

const std::vector<double> angles = {31.0, 33.5, 30.2, 34.8, 32.1, 29.4, 33.0, 31.7};

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double sample_std(const std::vector<double>& v) {
  const double m = mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// Eight photos of beds at known angles: the series' mean, std and standard error are those
// of its frames' angles (8 frames: one block level, stderr = std / sqrt(8)), and close to
// the exact angles' own statistics.
TEST(Series, MeanAndStandardErrorOfTheFrames) {
  TempDir t;
  for (std::size_t k = 0; k < angles.size(); ++k)
    ASSERT_TRUE(cv::imwrite((t.path / fmt::format("f{}.png", k)).string(), testing::render_photo(scene(angles[k], k + 1))));
  const PhotoSeries s = measure_photos(expand_patterns({(t.path / "f*.png").string()}), {}, {});
  ASSERT_EQ(s.frames.size(), angles.size());
  std::vector<double> measured;
  for (const FrameResult& r : s.frames) {
    ASSERT_TRUE(r.measurement) << r.source << ": " << r.skipped;
    measured.push_back(r.measurement->angle.angle_deg);
  }
  EXPECT_EQ(s.angle.frames, angles.size());
  EXPECT_NEAR(s.angle.mean, mean(measured), 1e-9);
  EXPECT_NEAR(s.angle.std, sample_std(measured), 1e-9);
  EXPECT_NEAR(s.angle.stderr_mean, sample_std(measured) / std::sqrt(8.0), 1e-9);
  EXPECT_NEAR(s.angle.mean, mean(angles), 0.5);
  EXPECT_NEAR(s.angle.std, sample_std(angles), 0.2);
  const nlohmann::json j = to_json(s);
  EXPECT_EQ(j["angle_deg"]["frames"], 8);
  EXPECT_EQ(j["frames"].size(), 8u);
  EXPECT_EQ(j["frames_skipped"], 0);
  EXPECT_EQ(j["frames"][0]["status"], "ok");
}

// The same frames as a Motion-JPEG video: every frame measured within 0.5 deg.
TEST(Series, VideoFrames) {
  TempDir t;
  const fs::path avi = t.path / "drum.avi";
  {
    cv::VideoWriter w(avi.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(480, 360));
    ASSERT_TRUE(w.isOpened());
    for (std::size_t k = 0; k < 4; ++k) w.write(testing::render_photo(scene(angles[k], k + 1)));
  }
  const PhotoSeries s = measure_photos({}, avi, {});
  ASSERT_EQ(s.frames.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    ASSERT_TRUE(s.frames[k].measurement) << s.frames[k].skipped;
    EXPECT_EQ(s.frames[k].frame, static_cast<long>(k));
    EXPECT_NEAR(s.frames[k].measurement->angle.angle_deg, angles[k], 0.5);
  }
}

// A video's frames are a time series: a clip of a slumping bed (the angle rising and
// collapsing twice in 12 frames: one complete swing) gets the run's statistic, whose error
// is then the std, where the same values as independent photos get block averaging's
// std / sqrt(n); a clip of many swings gets a small error again.
TEST(Series, VideoFramesAreATimeSeries) {
  const std::vector<double> slump = {40, 42, 44, 46, 48, 41, 40, 42, 44, 46, 48, 41};
  const Stat photos = stat_of(slump, false), video = stat_of(slump, true);
  EXPECT_NEAR(photos.mean, video.mean, 1e-12);
  EXPECT_NEAR(video.std, photos.std, 1e-12);
  EXPECT_LT(video.cycles, 2u);
  EXPECT_NEAR(video.stderr_mean, video.std, 1e-12);       // one swing: known no better than its std
  EXPECT_LT(photos.stderr_mean, 0.5 * video.stderr_mean);  // std / sqrt(12) as independent photos
  EXPECT_TRUE(video.time_series);
  EXPECT_FALSE(photos.time_series);
  std::vector<double> many;
  for (int k = 0; k < 20; ++k) many.insert(many.end(), slump.begin(), slump.begin() + 6);
  const Stat long_clip = stat_of(many, true);
  EXPECT_GE(long_clip.cycles, 15u);
  EXPECT_LT(long_clip.stderr_mean, 0.2 * long_clip.std);
  EXPECT_EQ(to_json(video)["cycles"], video.cycles);
  EXPECT_FALSE(to_json(photos).contains("cycles"));
}

// Frames that fail are skipped with their reason and never averaged in: an empty drum, a
// full drum, a picture without a drum, a file that is not an image.
TEST(Series, FailingFramesAreSkippedWithTheirReason) {
  TempDir t;
  ASSERT_TRUE(cv::imwrite((t.path / "a_good.png").string(), testing::render_photo(scene(30, 1))));
  PhotoScene empty = scene(30, 2);
  empty.surface = [](double) { return -1e9; };
  ASSERT_TRUE(cv::imwrite((t.path / "b_empty.png").string(), testing::render_photo(empty)));
  PhotoScene full = scene(30, 3);
  full.surface = [](double) { return 1e9; };
  ASSERT_TRUE(cv::imwrite((t.path / "c_full.png").string(), testing::render_photo(full)));
  cv::Mat noise(360, 480, CV_8UC3);
  cv::randu(noise, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(noise, noise, cv::Size(), 3);
  ASSERT_TRUE(cv::imwrite((t.path / "d_nodrum.png").string(), noise));
  std::ofstream(t.path / "e_text.png") << "not a picture";
  const PhotoSeries s = measure_photos(expand_patterns({(t.path / "*.png").string()}), {}, {});
  ASSERT_EQ(s.frames.size(), 5u);
  EXPECT_TRUE(s.frames[0].measurement);
  for (std::size_t k = 1; k < 5; ++k) {
    EXPECT_FALSE(s.frames[k].measurement) << s.frames[k].source;
    EXPECT_FALSE(s.frames[k].skipped.empty());
    std::printf("[ info ] %s: %s\n", fs::path(s.frames[k].source).filename().c_str(), s.frames[k].skipped.c_str());
  }
  EXPECT_NE(s.frames[1].skipped.find("empty or a full drum"), std::string::npos) << s.frames[1].skipped;
  EXPECT_NE(s.frames[2].skipped.find("empty or a full drum"), std::string::npos) << s.frames[2].skipped;
  EXPECT_NE(s.frames[3].skipped.find("no drum circle"), std::string::npos) << s.frames[3].skipped;
  EXPECT_NE(s.frames[4].skipped.find("e_text.png"), std::string::npos) << s.frames[4].skipped;
  EXPECT_EQ(s.angle.frames, 1u);
  EXPECT_NEAR(s.angle.mean, s.frames[0].measurement->angle.angle_deg, 1e-12);
  EXPECT_EQ(to_json(s)["frames_skipped"], 4);

  // Only failing frames: an error listing each, never an angle.
  try {
    measure_photos(expand_patterns({(t.path / "[bcde]_*.png").string()}), {}, {});
    ADD_FAILURE() << "no error without a measured frame";
  } catch (const Error& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("no frame of 4 gave a surface"), std::string::npos) << w;
    EXPECT_NE(w.find("d_nodrum.png"), std::string::npos) << w;
  }
}

}  // namespace
}  // namespace grancal::photo
