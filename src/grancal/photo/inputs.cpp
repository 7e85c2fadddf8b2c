#include "grancal/photo/inputs.hpp"

#include <glob.h>

#include <algorithm>
#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "grancal/core/error.hpp"

namespace grancal::photo {

namespace fs = std::filesystem;

namespace {

bool is_glob(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

std::vector<fs::path> glob_files(const std::string& pattern) {
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<fs::path> out;
  if (rc == 0) {
    for (std::size_t i = 0; i < g.gl_pathc; ++i) {
      const fs::path p(g.gl_pathv[i]);
      if (fs::is_regular_file(p)) out.emplace_back(p);
    }
  }
  globfree(&g);
  if (rc != 0 && rc != GLOB_NOMATCH) throw Error(fmt::format("'{}': cannot expand the pattern (glob error {})", pattern, rc));
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<unsigned char> file_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fmt::format("'{}': cannot be opened for reading", file.string()));
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A JPEG's entropy-coded data cannot hold FF D9 (an FF there is stuffed as FF 00), so a
// complete file has an end-of-image marker after the start of its last scan (FF DA).
// Trailing data after the marker (some cameras add it) is allowed.
bool jpeg_complete(const std::vector<unsigned char>& b) {
  std::size_t last_sos = 0, last_eoi = 0;
  for (std::size_t i = 0; i + 1 < b.size(); ++i) {
    if (b[i] != 0xFF) continue;
    if (b[i + 1] == 0xDA) last_sos = i;
    if (b[i + 1] == 0xD9) last_eoi = i;
  }
  return last_sos > 0 && last_eoi > last_sos;
}

}  // namespace

std::vector<fs::path> expand_patterns(const std::vector<std::string>& patterns) {
  std::vector<fs::path> out;
  for (const std::string& p : patterns) {
    if (!is_glob(p)) {
      if (!fs::exists(p)) throw Error(fmt::format("'{}' does not exist", p));
      if (!fs::is_regular_file(p)) throw Error(fmt::format("'{}' is not a file", p));
      out.emplace_back(p);
      continue;
    }
    const std::vector<fs::path> found = glob_files(p);
    if (found.empty()) throw Error(fmt::format("the pattern '{}' matches no file", p));
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

cv::Mat read_image(const fs::path& file) {
  if (!fs::is_regular_file(file)) throw Error(fmt::format("'{}' does not exist or is not a file", file.string()));
  const std::vector<unsigned char> bytes = file_bytes(file);
  if (bytes.empty()) throw Error(fmt::format("'{}' is empty, not an image", file.string()));
  if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF && !jpeg_complete(bytes))
    throw Error(fmt::format("'{}' is a truncated JPEG (no end-of-image marker after its last scan)", file.string()));
  cv::Mat img;
  try {
    // IMREAD_COLOR applies the EXIF orientation (IMREAD_IGNORE_ORIENTATION is not set).
    img = cv::imread(file.string(), cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw Error(fmt::format("'{}' cannot be decoded as an image: {}", file.string(), e.what()));
  }
  if (img.empty())
    throw Error(fmt::format("'{}' is not an image that can be decoded (JPEG, PNG, BMP or TIFF expected)", file.string()));
  return img;
}

std::size_t read_video(const fs::path& file, const VideoSettings& s,
                       const std::function<void(std::size_t, const cv::Mat&)>& visit) {
  if (!fs::is_regular_file(file)) throw Error(fmt::format("video '{}' does not exist or is not a file", file.string()));
  if (s.stride == 0) throw ParameterError("video stride", "must be >= 1");
  // FFmpeg reads every common container and codec; OpenCV's own reader the Motion-JPEG AVIs
  // it writes. Named rather than CAP_ANY, which also probes GStreamer and its camera plugins
  // for a file (slow, and they leak at start-up: LeakSanitizer in ./test.sh).
  cv::VideoCapture cap;
  for (const int backend : {cv::CAP_FFMPEG, cv::CAP_OPENCV_MJPEG}) {
    try {
      if (cap.open(file.string(), backend)) break;
    } catch (const cv::Exception& e) {
      throw Error(fmt::format("video '{}' cannot be opened: {}", file.string(), e.what()));
    }
  }
  if (!cap.isOpened()) throw Error(fmt::format("video '{}' cannot be opened or decoded (no backend reads it)", file.string()));
  std::size_t index = 0, used = 0;
  cv::Mat frame;
  while (s.max_frames == 0 || used < s.max_frames) {
    bool ok = false;
    try {
      ok = cap.read(frame);
    } catch (const cv::Exception&) {
      ok = false;  // a frame the decoder fails on ends the video
    }
    if (!ok || frame.empty()) break;
    if (index % s.stride == 0) {
      cv::Mat bgr;
      if (frame.channels() == 3) bgr = frame;
      else if (frame.channels() == 1) cv::merge(std::vector<cv::Mat>{frame, frame, frame}, bgr);
      else throw Error(fmt::format("video '{}': frame {} has {} channels", file.string(), index, frame.channels()));
      visit(index, bgr);
      ++used;
    }
    ++index;
  }
  if (index == 0) throw Error(fmt::format("video '{}' yields no frame that can be decoded", file.string()));
  return index;
}

}  // namespace grancal::photo
