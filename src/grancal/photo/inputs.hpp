#pragma once
// Reading photographs and the frames of videos for the photo measurement.
//  - stills: JPEG, PNG, BMP, TIFF through OpenCV's imread, which turns a JPEG by its EXIF
//    orientation tag; a JPEG without an end-of-image marker after its last scan is refused as
//    truncated (libjpeg would fill the missing rows with grey and decode it anyway);
//  - patterns: shell globs ('*', '?', '[...]', also in folder names), expanded in sorted order;
//  - videos: OpenCV's VideoCapture (its FFmpeg and built-in MJPEG backends).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace grancal::photo {

// Expands each pattern (a plain path must exist; a glob must match at least one file).
// Throws grancal::Error naming the pattern otherwise.
std::vector<std::filesystem::path> expand_patterns(const std::vector<std::string>& patterns);

// The image as 8-bit BGR. Throws grancal::Error naming the file when it is missing, is not
// an image OpenCV can decode, or is a truncated JPEG.
cv::Mat read_image(const std::filesystem::path& file);

struct VideoSettings {
  std::size_t stride = 1;      // use every stride-th frame
  std::size_t max_frames = 0;  // stop after this many used frames; 0 = all
};

// Calls visit(index, frame) for the used frames (index counts all frames from 0). Throws
// grancal::Error naming the file when it cannot be opened or yields no frame at all.
// Returns the number of frames read.
std::size_t read_video(const std::filesystem::path& file, const VideoSettings& settings,
                       const std::function<void(std::size_t index, const cv::Mat& bgr)>& visit);

}  // namespace grancal::photo
