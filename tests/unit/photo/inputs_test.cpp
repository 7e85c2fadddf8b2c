#include "grancal/photo/inputs.hpp"

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "grancal/core/error.hpp"
#include "rendered_photo.hpp"

namespace grancal::photo {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir()
      : path(fs::temp_directory_path() / ("grancal_photo_inputs_" + std::to_string(::getpid()) + "_" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

void write_bytes(const fs::path& p, const std::vector<unsigned char>& b) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

template <typename F>
void expect_error_naming(const std::string& name, const std::string& words, F&& f) {
  try {
    f();
    ADD_FAILURE() << "no error for " << name;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

cv::Mat small_photo() {
  testing::PhotoScene s;
  s.width = 320, s.height = 240, s.cx = 160, s.cy = 120, s.R = 90, s.grain_radius = 1.5;
  s.surface = testing::plane_surface(30, s.R);
  return testing::render_photo(s);
}

TEST(Inputs, ReadsPngAndJpeg) {
  TempDir t;
  const cv::Mat img = small_photo();
  ASSERT_TRUE(cv::imwrite((t.path / "a.png").string(), img));
  ASSERT_TRUE(cv::imwrite((t.path / "b.jpg").string(), img));
  const cv::Mat png = read_image(t.path / "a.png"), jpg = read_image(t.path / "b.jpg");
  EXPECT_EQ(png.size(), img.size());
  EXPECT_EQ(cv::norm(png, img, cv::NORM_INF), 0.0);  // lossless
  EXPECT_EQ(jpg.size(), img.size());
  EXPECT_EQ(jpg.type(), CV_8UC3);
}

TEST(Inputs, NotAnImageTruncatedJpegAndMissingFileNameTheFile) {
  TempDir t;
  std::ofstream(t.path / "notes.jpg") << "these are notes, not a photo\n";
  expect_error_naming("notes.jpg", "not an image", [&] { read_image(t.path / "notes.jpg"); });
  std::vector<unsigned char> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", small_photo(), jpeg));
  jpeg.resize(jpeg.size() / 2);
  write_bytes(t.path / "cut.jpg", jpeg);
  expect_error_naming("cut.jpg", "truncated JPEG", [&] { read_image(t.path / "cut.jpg"); });
  std::vector<unsigned char> png;
  ASSERT_TRUE(cv::imencode(".png", small_photo(), png));
  png.resize(png.size() / 2);
  write_bytes(t.path / "cut.png", png);
  expect_error_naming("cut.png", "not an image", [&] { read_image(t.path / "cut.png"); });
  expect_error_naming("absent.png", "does not exist", [&] { read_image(t.path / "absent.png"); });
  write_bytes(t.path / "empty.png", {});
  expect_error_naming("empty.png", "empty", [&] { read_image(t.path / "empty.png"); });
}

TEST(Inputs, GlobsExpandSortedAndAnEmptyMatchIsAnError) {
  TempDir t;
  for (const char* n : {"f2.png", "f1.png", "f10.png", "other.txt"}) std::ofstream(t.path / n) << "x";
  const auto files = expand_patterns({(t.path / "f*.png").string()});
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].filename(), "f1.png");
  EXPECT_EQ(files[1].filename(), "f10.png");
  EXPECT_EQ(files[2].filename(), "f2.png");
  expect_error_naming("g*.png", "matches no file", [&] { expand_patterns({(t.path / "g*.png").string()}); });
  expect_error_naming("nothing.png", "does not exist", [&] { expand_patterns({(t.path / "nothing.png").string()}); });
}

// OpenCV writes and reads Motion-JPEG AVI with its built-in codec (no FFmpeg needed).
TEST(Inputs, VideoFramesWithStrideAndUndecodableVideo) {
  TempDir t;
  const fs::path avi = t.path / "drum.avi";
  {
    cv::VideoWriter w(avi.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, cv::Size(320, 240));
    ASSERT_TRUE(w.isOpened());
    for (int k = 0; k < 6; ++k) w.write(small_photo());
  }
  std::vector<std::size_t> seen;
  const std::size_t total = read_video(avi, {2, 0}, [&](std::size_t i, const cv::Mat& f) {
    seen.push_back(i);
    EXPECT_EQ(f.size(), cv::Size(320, 240));
  });
  EXPECT_EQ(total, 6u);
  EXPECT_EQ(seen, (std::vector<std::size_t>{0, 2, 4}));
  std::vector<unsigned char> junk(4096);
  for (std::size_t k = 0; k < junk.size(); ++k) junk[k] = static_cast<unsigned char>((k * 7919) % 251);
  write_bytes(t.path / "junk.avi", junk);
  expect_error_naming("junk.avi", "video", [&] { read_video(t.path / "junk.avi", {}, [](std::size_t, const cv::Mat&) {}); });
  expect_error_naming("none.mp4", "does not exist", [&] { read_video(t.path / "none.mp4", {}, [](std::size_t, const cv::Mat&) {}); });
}

}  // namespace
}  // namespace grancal::photo
