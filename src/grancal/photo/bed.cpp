#include "grancal/photo/bed.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::photo {

namespace {

cv::Mat disc_mask(cv::Size size, const Circle& c, double radius) {
  cv::Mat m = cv::Mat::zeros(size, CV_8U);
  // drawn at 1/16 px precision (shift 4)
  cv::circle(m, cv::Point(static_cast<int>(std::lround(c.x * 16)), static_cast<int>(std::lround(c.y * 16))),
             static_cast<int>(std::lround(radius * 16)), cv::Scalar(255), cv::FILLED, cv::LINE_8, 4);
  return m;
}

double mean_in_disc(const cv::Mat& f, cv::Point2d centre, double radius) {
  const cv::Mat m = disc_mask(f.size(), {centre.x, centre.y, 0}, radius);
  if (cv::countNonZero(m) == 0) return NAN;
  return cv::mean(f, m)[0];
}

cv::Mat structuring_disc(double radius) {
  const int r = std::max(1, static_cast<int>(std::lround(radius)));
  return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
}

// The connected component of `mask` holding `seed` (its pixel or the nearest set pixel
// within radius), or an empty Mat.
cv::Mat component_at(const cv::Mat& mask, cv::Point2d seed, double radius) {
  cv::Mat labels;
  cv::connectedComponents(mask, labels, 8, CV_32S);
  const cv::Mat near = disc_mask(mask.size(), {seed.x, seed.y, 0}, radius);
  std::vector<int> count;
  for (int y = 0; y < labels.rows; ++y)
    for (int x = 0; x < labels.cols; ++x) {
      if (!near.at<std::uint8_t>(y, x)) continue;
      const int l = labels.at<int>(y, x);
      if (l <= 0) continue;
      if (static_cast<std::size_t>(l) >= count.size()) count.resize(static_cast<std::size_t>(l) + 1, 0);
      ++count[static_cast<std::size_t>(l)];
    }
  if (count.empty()) return {};
  const int best = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
  cv::Mat out = labels == best;
  return out;
}

}  // namespace

const char* to_string(BedLighting l) {
  switch (l) {
    case BedLighting::automatic: return "auto";
    case BedLighting::bright: return "bright";
    case BedLighting::dark: return "dark";
  }
  return "?";
}

cv::Point2d horizontal_in_image(double roll_deg) {
  const double r = roll_deg * pi / 180;
  return {std::cos(r), -std::sin(r)};
}

cv::Point2d up_in_image(double roll_deg) {
  const double r = roll_deg * pi / 180;
  return {-std::sin(r), -std::cos(r)};
}

BedRegion segment_bed(const cv::Mat& gray, const Circle& c, double roll_deg, const BedSettings& s) {
  if (gray.empty() || gray.type() != CV_8UC1) throw Error("bed: an 8-bit grey image is expected");
  require_positive("drum radius (px)", c.r);
  BedRegion b;
  const double R = c.r, inner = R * (1 - s.rim_margin_fraction);
  b.interior = disc_mask(gray.size(), c, inner);
  if (cv::countNonZero(b.interior) < 100) throw Error(fmt::format("the drum circle (radius {:.1f} px) is too small", R));

  cv::Mat raw;
  gray.convertTo(raw, CV_32F);
  const cv::Point2d up = up_in_image(roll_deg), centre(c.x, c.y);
  const double bottom = mean_in_disc(raw, centre - 0.8 * R * up, 0.08 * R);
  const double top = mean_in_disc(raw, centre + 0.8 * R * up, 0.08 * R);
  if (!std::isfinite(bottom) || !std::isfinite(top))
    throw Error("the bottom or the top of the drum lies outside the image: cannot tell bed from empty drum");
  b.lighting = s.lighting;
  if (b.lighting == BedLighting::automatic) b.lighting = bottom >= top ? BedLighting::bright : BedLighting::dark;
  const double difference = b.lighting == BedLighting::bright ? bottom - top : top - bottom;
  b.contrast = difference / 255.0;
  if (b.contrast < s.min_contrast) {
    throw Error(fmt::format("no bed seen: the bottom of the drum (mean grey {:.0f}) and its top ({:.0f}) differ by {:.1f}% "
                            "of the grey range, less than {:.0f}%{}: an empty or a full drum, or the wrong drum circle",
                            bottom, top, 100 * std::abs(bottom - top) / 255, 100 * s.min_contrast,
                            s.lighting == BedLighting::automatic
                                ? ""
                                : fmt::format(" the way --bed {} expects", to_string(s.lighting))));
  }

  b.signal = b.lighting == BedLighting::bright ? raw : 255.0f - raw;
  cv::GaussianBlur(b.signal, b.signal, cv::Size(), std::max(0.8, s.smoothing_fraction * R));

  // Otsu's threshold over the interior's pixels only.
  cv::Mat values8;
  {
    cv::Mat s8;
    b.signal.convertTo(s8, CV_8U);
    std::vector<std::uint8_t> v;
    v.reserve(static_cast<std::size_t>(cv::countNonZero(b.interior)));
    for (int y = 0; y < s8.rows; ++y)
      for (int x = 0; x < s8.cols; ++x)
        if (b.interior.at<std::uint8_t>(y, x)) v.push_back(s8.at<std::uint8_t>(y, x));
    values8 = cv::Mat(1, static_cast<int>(v.size()), CV_8U, v.data()).clone();
  }
  cv::Mat ignored;
  b.threshold = cv::threshold(values8, ignored, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);

  cv::Mat mask = (b.signal > b.threshold) & b.interior;
  const cv::Mat disc = structuring_disc(s.open_fraction * R);
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, disc);
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, disc);
  mask &= b.interior;

  cv::Mat bed = component_at(mask, centre - 0.8 * R * up, 0.08 * R);
  if (bed.empty()) throw Error("no bed seen: nothing above the threshold at the bottom of the drum");
  // Fill the holes: every part of the interior not connected to the empty top is bed.
  const cv::Mat empty = component_at(b.interior & ~bed, centre + 0.8 * R * up, 0.08 * R);
  b.mask = empty.empty() ? b.interior.clone() : (b.interior & ~empty);
  b.fill_fraction = static_cast<double>(cv::countNonZero(b.mask)) / cv::countNonZero(b.interior);
  if (b.fill_fraction < s.min_fill || b.fill_fraction > s.max_fill)
    throw Error(fmt::format("the bed covers {:.1f}% of the drum: an empty or a full drum has no surface to measure",
                            100 * b.fill_fraction));
  return b;
}

}  // namespace grancal::photo
