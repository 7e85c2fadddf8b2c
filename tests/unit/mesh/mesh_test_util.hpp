#pragma once
// Small shared scenes and a scratch directory for the mesh tests.
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>

#include <gtest/gtest.h>

#include "grancal/mesh/triangle_mesh.hpp"

namespace grancal::mesh::testing {

// Component-wise EXPECT_NEAR.
inline void expect_near(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

// A fresh directory under the system temp dir, removed when the object goes away.
class ScratchDir {
 public:
  explicit ScratchDir(std::string_view tag) {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("grancal_mesh_" + std::string(tag) + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  std::filesystem::path file(std::string_view name, std::string_view content) const {
    const auto p = path_ / std::string(name);
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }
  std::filesystem::path operator/(std::string_view name) const { return path_ / std::string(name); }

 private:
  std::filesystem::path path_;
};

// The square [0, n h] x [0, n h] in the plane z = 0, each grid cell split into two
// triangles along its diagonal; normals +z.
inline TriangleSoup flat_grid(int n, double h) {
  TriangleSoup soup;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec3 a{i * h, j * h, 0}, b{(i + 1) * h, j * h, 0}, c{(i + 1) * h, (j + 1) * h, 0}, d{i * h, (j + 1) * h, 0};
      soup.push_back({a, b, c});
      soup.push_back({a, c, d});
    }
  return soup;
}

// Axis-aligned box [lo, hi], two triangles per face, outward normals; without_top leaves
// out the z = hi.z face (an open box).
inline TriangleSoup box_soup(const Vec3& lo, const Vec3& hi, bool without_top = false) {
  const Vec3 p[8] = {{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
                     {lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  // Each face as a counter-clockwise quad seen from outside.
  const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
  TriangleSoup soup;
  for (int f = 0; f < 6; ++f) {
    if (without_top && f == 1) continue;
    const int* q = faces[f];
    soup.push_back({p[q[0]], p[q[1]], p[q[2]]});
    soup.push_back({p[q[0]], p[q[2]], p[q[3]]});
  }
  return soup;
}

}  // namespace grancal::mesh::testing
