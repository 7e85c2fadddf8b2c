#pragma once
// A renderer of drum photos for the photo tests: a drum seen through its front plate, with
// its bed of spheres, drawn as a camera would show it, with a surface known exactly from
// the geometry.
//  - front-lit: bright shaded spheres (Lambert with a small specular highlight, albedo
//    varying per grain) on a dark drum interior, a bright metal rim, a shaft at the centre,
//    glare on the plate (a soft highlight and a thin streak), uneven exposure (a gradient
//    across the frame), vignetting, Gaussian blur and noise;
//  - backlit: dark silhouettes on a bright field, a dark rim and shaft, an uneven light
//    panel, vignetting, blur and noise.
// The drum frame is the one of photo/surface.hpp: u along the true horizontal, v up, pixels
// from the drum centre; a camera roll turns it in the image. Grains come from a disordered
// packing of the region below the surface v = f(u) (their centres at least half a radius
// below it; packed_grains), or are given (a simulated bed's front layer).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <unordered_map>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "grancal/core/constants.hpp"

namespace grancal::testing {

enum class Lighting { front, back };

struct Grain {
  double u = 0, v = 0, r = 0;  // px, drum frame
  double depth = 0;            // distance from the front plate (smaller is in front)
  double albedo = 0.9;
};

struct PhotoScene {
  int width = 800, height = 600;
  double cx = 400, cy = 300, R = 230;  // drum interior circle, px
  double rim_width = 0.08;             // rim ring, share of R
  Lighting lighting = Lighting::front;
  std::function<double(double)> surface;  // v = f(u), px; used when grains is empty
  double grain_radius = 3.0;              // px
  std::vector<Grain> grains;              // given grains (then surface is not used)
  double roll_deg = 0;
  bool glare = true, shaft = true;
  double exposure_gradient = 0.25;  // relative change of exposure across the frame's width
  double vignetting = 0.3;          // relative darkening at the frame's corners
  double noise_sigma = 5;           // grey levels
  double blur_sigma = 1.0;          // px
  std::uint64_t seed = 1;
};

// A plane surface at angle_deg (high on the right when high_right) whose distance below
// the drum centre is depth_radii * R.
inline std::function<double(double)> plane_surface(double angle_deg, double R, double depth_radii = 0.32,
                                                   bool high_right = true) {
  const double t = std::tan(angle_deg * pi / 180) * (high_right ? 1 : -1);
  const double offset = depth_radii * R / std::cos(angle_deg * pi / 180);
  return [t, offset](double u) { return t * u - offset; };
}

// Share of the drum's disc below v = f(u) (midpoint rule over 4000 columns).
inline double fill_fraction_below(const std::function<double(double)>& f, double R) {
  double area = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const double u = -R + (k + 0.5) * 2 * R / n, half = std::sqrt(R * R - u * u);
    area += std::clamp(f(u) + half, 0.0, 2 * half) * 2 * R / n;
  }
  return area / (pi * R * R);
}

// A disordered packing: random sequential addition of discs (radius r, 5 % size spread)
// in the region below the surface, their centres at least half a radius below it, until
// 3000 attempts in a row fail (about half of the area covered; the grains behind show
// through the gaps).
inline std::vector<Grain> packed_grains(const PhotoScene& s, std::mt19937_64& rng) {
  std::vector<Grain> out;
  if (!s.surface) return out;
  std::uniform_real_distribution<double> unit(0, 1), albedo(0.75, 1.0), size(0.95, 1.05);
  const double r = s.grain_radius, cell = 2.2 * r;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  auto key = [&](int i, int j) { return (static_cast<std::int64_t>(i) << 32) ^ (static_cast<std::int64_t>(j) & 0xffffffff); };
  int misses = 0, outside = 0;
  while (misses < 3000 && outside < 200000) {  // the second bound: a region without room
    const double u = (2 * unit(rng) - 1) * s.R, v = (2 * unit(rng) - 1) * s.R, gr = r * size(rng);
    if (std::hypot(u, v) > s.R - gr || v > s.surface(u) - 0.5 * r) {
      ++outside;
      continue;
    }
    outside = 0;
    const int ci = static_cast<int>(std::floor(u / cell)), cj = static_cast<int>(std::floor(v / cell));
    bool free = true;
    for (int di = -1; di <= 1 && free; ++di)
      for (int dj = -1; dj <= 1 && free; ++dj) {
        const auto it = grid.find(key(ci + di, cj + dj));
        if (it == grid.end()) continue;
        for (std::size_t k : it->second)
          if (std::hypot(u - out[k].u, v - out[k].v) < gr + out[k].r) free = false;
      }
    if (!free) {
      ++misses;
      continue;
    }
    misses = 0;
    grid[key(ci, cj)].push_back(out.size());
    out.push_back({u, v, gr, 0.0, albedo(rng)});
  }
  return out;
}

inline cv::Mat render_photo(const PhotoScene& s) {
  std::mt19937_64 rng(s.seed);
  const std::vector<Grain> grains = s.grains.empty() ? packed_grains(s, rng) : s.grains;
  double rmax = 0;
  for (const Grain& g : grains) rmax = std::max(rmax, g.r);
  const double cell = std::max(1.0, 2 * rmax);
  auto key = [&](double u, double v) {
    return (static_cast<std::int64_t>(std::floor(u / cell)) << 32) ^ (static_cast<std::int64_t>(std::floor(v / cell)) & 0xffffffff);
  };
  std::unordered_map<std::int64_t, std::vector<std::size_t>> hash;
  for (std::size_t k = 0; k < grains.size(); ++k) hash[key(grains[k].u, grains[k].v)].push_back(k);

  const double rho = s.roll_deg * pi / 180;
  const cv::Point2d h(std::cos(rho), -std::sin(rho)), up(-std::sin(rho), -std::cos(rho));
  const bool front = s.lighting == Lighting::front;
  const std::function<double(double)> deep = s.surface;  // below it, less a few radii, the bed is solid
  cv::Mat img(s.height, s.width, CV_32FC3);
  const double corner = std::hypot(s.width / 2.0, s.height / 2.0);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const cv::Point2d d(x - s.cx, y - s.cy);
      const double u = d.dot(h), v = d.dot(up), dist = std::hypot(u, v);
      double grey;
      cv::Vec3f tint(1, 1, 1);
      if (dist > s.R * (1 + s.rim_width)) {
        grey = front ? 95 : 210;
      } else if (dist > s.R) {
        grey = front ? 165 : 35;
        if (front && s.glare && v > 0.6 * s.R && u > 0) grey += 50;  // a specular band on the rim
      } else {
        grey = front ? 22 : 228;
        tint = front ? cv::Vec3f(1.15f, 1.0f, 0.9f) : cv::Vec3f(1, 1, 1);
        if (s.shaft && dist < 0.05 * s.R) grey = front ? 140 : 30;
        if (deep && v < deep(u) - 1.5 * s.grain_radius) grey = front ? 75 : 28;  // grains behind the front ones
        const Grain* hit = nullptr;
        double nz = 0;
        const int ci = static_cast<int>(std::floor(u / cell)), cj = static_cast<int>(std::floor(v / cell));
        for (int di = -1; di <= 1; ++di)
          for (int dj = -1; dj <= 1; ++dj) {
            const auto it = hash.find((static_cast<std::int64_t>(ci + di) << 32) ^ (static_cast<std::int64_t>(cj + dj) & 0xffffffff));
            if (it == hash.end()) continue;
            for (std::size_t k : it->second) {
              const Grain& g = grains[k];
              const double q = std::hypot(u - g.u, v - g.v);
              if (q >= g.r || (hit && g.depth >= hit->depth)) continue;
              hit = &g;
              nz = std::sqrt(1 - (q / g.r) * (q / g.r));
            }
          }
        if (hit) {
          tint = front ? cv::Vec3f(0.92f, 1.0f, 1.06f) : cv::Vec3f(1, 1, 1);
          grey = front ? hit->albedo * (60 + 170 * std::pow(nz, 0.8)) + 40 * std::pow(nz, 20) : 25 + 25 * (1 - nz);
        }
        if (front && s.glare) {  // on the plate, in front of everything
          const double gu = u + 0.35 * s.R, gv = v - 0.5 * s.R;
          grey += 70 * std::exp(-(gu * gu + gv * gv) / (2 * std::pow(0.12 * s.R, 2)));
          const double su = u - 0.3 * s.R, sv = v - 0.55 * s.R;  // a thin streak at 60 deg
          const double across = std::abs(-std::sin(pi / 3) * su + std::cos(pi / 3) * sv);
          const double along = std::cos(pi / 3) * su + std::sin(pi / 3) * sv;
          if (across < 1.2 && std::abs(along) < 0.3 * s.R) grey += 90;
        }
      }
      const double exposure = (1 + s.exposure_gradient * (x - s.width / 2.0) / s.width) *
                              (1 - s.vignetting * std::pow(std::hypot(x - s.width / 2.0, y - s.height / 2.0) / corner, 2));
      img.at<cv::Vec3f>(y, x) = tint * static_cast<float>(grey * exposure);
    }
  if (s.blur_sigma > 0) cv::GaussianBlur(img, img, cv::Size(), s.blur_sigma);
  if (s.noise_sigma > 0) {
    cv::Mat noise(img.size(), CV_32FC3);
    cv::theRNG().state = s.seed;
    cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(s.noise_sigma));
    img += noise;
  }
  cv::Mat out;
  img.convertTo(out, CV_8UC3);  // saturating
  return out;
}

}  // namespace grancal::testing
