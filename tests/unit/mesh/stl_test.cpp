#include "grancal/mesh/stl.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "unit/mesh/mesh_test_util.hpp"

namespace grancal::mesh {
namespace {

using testing::ScratchDir;

const char* const good_ascii =
    "solid tetra\n"
    "  facet normal 0 0 -1\n    outer loop\n      vertex 0 0 0\n      vertex 0 1 0\n      vertex 1 0 0\n    endloop\n  endfacet\n"
    "  facet normal 0 -1 0\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n      vertex 0 0 1\n    endloop\n  endfacet\n"
    "  facet normal -1 0 0\n    outer loop\n      vertex 0 0 0\n      vertex 0 0 1\n      vertex 0 1 0\n    endloop\n  endfacet\n"
    "  facet normal 1 1 1\n    outer loop\n      vertex 1 0 0\n      vertex 0 1 0\n      vertex 0 0 1\n    endloop\n  endfacet\n"
    "endsolid tetra\n";

// Message of the InputError thrown by reading `content` as file `name` (empty if none).
std::string read_error(const ScratchDir& dir, const std::string& name, const std::string& content) {
  const auto path = dir.file(name, content);
  try {
    read_stl_triangles(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

std::string binary_with(std::uint32_t declared, std::size_t records, std::string header = std::string(80, ' ')) {
  header.resize(80, ' ');
  std::string s = header;
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((declared >> (8 * i)) & 0xffu));
  s.append(records * 50, '\0');
  return s;
}

TriangleSoup sample_soup() {
  return {{Vec3{0.1, 0.2, 0.3}, Vec3{1.0 / 3.0, 0.0, 2.5e-3}, Vec3{-7.25, 1e-7, 3.0}},
          {Vec3{0.0, 0.0, 0.0}, Vec3{1.0, 0.0, 0.0}, Vec3{0.0, 1.0, 0.0}}};
}

TEST(Stl, AsciiRoundTripIsExact) {
  ScratchDir dir("ascii_rt");
  const TriangleSoup soup = sample_soup();
  write_stl(dir / "a.stl", soup, StlFormat::ascii, "sample");
  const StlContents back = read_stl_triangles(dir / "a.stl");
  EXPECT_EQ(back.format, StlFormat::ascii);
  EXPECT_EQ(back.name, "sample");
  ASSERT_EQ(back.triangles.size(), soup.size());
  for (std::size_t t = 0; t < soup.size(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(back.triangles[t][k], soup[t][k]) << "shortest round-trip formatting must be exact";
}

TEST(Stl, BinaryRoundTripWithinFloatPrecision) {
  ScratchDir dir("binary_rt");
  const TriangleSoup soup = sample_soup();
  write_stl(dir / "b.stl", soup, StlFormat::binary);
  EXPECT_EQ(std::filesystem::file_size(dir / "b.stl"), 84u + 50u * soup.size());
  const StlContents back = read_stl_triangles(dir / "b.stl");
  EXPECT_EQ(back.format, StlFormat::binary);
  ASSERT_EQ(back.triangles.size(), soup.size());
  for (std::size_t t = 0; t < soup.size(); ++t)
    for (int k = 0; k < 3; ++k)
      for (int a = 0; a < 3; ++a)  // float32 rounding: relative error <= 2^-24
        EXPECT_NEAR(back.triangles[t][k][a], soup[t][k][a], 6e-8 * std::abs(soup[t][k][a]) + 1e-300);
}

TEST(Stl, FormatDetectedFromContentNotExtension) {
  ScratchDir dir("detect");
  // ASCII content in a file named .bin is read as ASCII.
  EXPECT_EQ(read_stl_triangles(dir.file("mesh.bin", good_ascii)).format, StlFormat::ascii);
  // A binary file whose header starts with "solid" (as many exporters write) is binary.
  const std::string binary = binary_with(1, 1, "solid exported by some CAD tool");
  const StlContents c = read_stl_triangles(dir.file("mesh.txt", binary));
  EXPECT_EQ(c.format, StlFormat::binary);
  EXPECT_EQ(c.triangles.size(), 1u);
}

TEST(Stl, AsciiKeywordsAreCaseInsensitiveAndMultipleSolidsAreRead) {
  ScratchDir dir("case");
  const std::string text = std::string(good_ascii) +
                           "SOLID second\nFACET NORMAL 0 0 1\nOUTER LOOP\nVERTEX 0 0 5\nVERTEX 1 0 5\nVERTEX 0 1 +5.0\n"
                           "ENDLOOP\nENDFACET\nENDSOLID second\n";
  EXPECT_EQ(read_stl_triangles(dir.file("m.stl", text)).triangles.size(), 5u);
}

TEST(Stl, AsciiErrorsNameFileAndLine) {
  ScratchDir dir("ascii_err");
  const std::string head = "solid x\n  facet normal 0 0 1\n    outer loop\n      vertex 0 0 0\n      vertex 1 0 0\n";
  // Line 6 holds the bad token in each case.
  std::string e = read_error(dir, "nonnum.stl", head + "      vertex 0 abc 0\n    endloop\n  endfacet\nendsolid x\n");
  EXPECT_NE(e.find("nonnum.stl:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number for the vertex y coordinate, got 'abc'"), std::string::npos) << e;

  e = read_error(dir, "nan.stl", head + "      vertex 0 0 nan\n    endloop\n  endfacet\nendsolid x\n");
  EXPECT_NE(e.find("nan.stl:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;

  e = read_error(dir, "huge.stl", head + "      vertex 1e999 0 0\n    endloop\n  endfacet\nendsolid x\n");
  EXPECT_NE(e.find("huge.stl:6:"), std::string::npos) << e;
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;

  e = read_error(dir, "noloop.stl", head + "      vertex 0 1 0\n  endfacet\nendsolid x\n");
  EXPECT_NE(e.find("noloop.stl:7:"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 'endloop' after the third vertex, got 'endfacet'"), std::string::npos) << e;

  e = read_error(dir, "nofacet.stl", head + "      vertex 0 1 0\n    endloop\n  facet normal 0 0 1\n");
  EXPECT_NE(e.find("nofacet.stl:8:"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 'endfacet' after 'endloop', got 'facet'"), std::string::npos) << e;

  e = read_error(dir, "eof.stl", head + "      vertex 0 1 0\n    endloop\n");
  EXPECT_NE(e.find("eof.stl:7:"), std::string::npos) << e;
  EXPECT_NE(e.find("unexpected end of file: expected 'endfacet'"), std::string::npos) << e;

  e = read_error(dir, "quad.stl", head + "      vertex 0 1 0\n      vertex 1 1 0\n    endloop\n  endfacet\nendsolid x\n");
  EXPECT_NE(e.find("quad.stl:7:"), std::string::npos) << e;
  EXPECT_NE(e.find("got 'vertex'"), std::string::npos) << e;

  e = read_error(dir, "noend.stl", "solid x\n");
  EXPECT_NE(e.find("noend.stl:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 'facet' or 'endsolid'"), std::string::npos) << e;
}

TEST(Stl, BinaryErrorsNameFileAndSizes) {
  ScratchDir dir("binary_err");
  std::string e = read_error(dir, "short.stl", std::string(40, '\0'));
  EXPECT_NE(e.find("short.stl: truncated binary STL: 40 bytes"), std::string::npos) << e;

  e = read_error(dir, "cut.stl", binary_with(3, 2));  // declares 3 triangles, holds 2
  EXPECT_NE(e.find("cut.stl: binary STL header declares 3 triangles, which need 234 bytes, but the file has 184 bytes "
                   "(truncated)"),
            std::string::npos)
      << e;

  e = read_error(dir, "long.stl", binary_with(1, 2));
  EXPECT_NE(e.find("declares 1 triangles, which need 134 bytes, but the file has 184 bytes"), std::string::npos) << e;

  std::string nan_file = binary_with(1, 1);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan_file.data() + 84 + 12 + 12 + 4, &nan, 4);  // second vertex, y
  e = read_error(dir, "nan.stl", nan_file);
  EXPECT_NE(e.find("nan.stl: binary STL triangle 0 (byte offset 84): vertex 2 has a non-finite coordinate"),
            std::string::npos)
      << e;

  e = read_error(dir, "empty.stl", "");
  EXPECT_NE(e.find("empty.stl: truncated binary STL: 0 bytes"), std::string::npos) << e;
}

TEST(Stl, LoadDropsAndCountsDegenerateTriangles) {
  ScratchDir dir("degenerate");
  TriangleSoup soup = testing::flat_grid(2, 1.0);  // 8 good triangles
  soup.push_back({Vec3{0, 0, 0}, Vec3{1, 1, 0}, Vec3{2, 2, 0}});  // collinear: zero area
  soup.push_back({Vec3{0, 0, 1}, Vec3{0, 0, 1}, Vec3{1, 0, 1}});  // repeated corner
  write_stl(dir / "d.stl", soup, StlFormat::binary);
  const LoadedStl loaded = load_stl(dir / "d.stl");
  EXPECT_EQ(loaded.triangles_in_file, 10u);
  EXPECT_EQ(loaded.mesh.degenerate_dropped(), 2u);
  EXPECT_EQ(loaded.mesh.triangle_count(), 8u);
}

TEST(Stl, LoadAppliesTransformScaleTranslateRotate) {
  ScratchDir dir("transform");
  write_stl(dir / "t.stl", TriangleSoup{{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}}, StlFormat::ascii);
  LoadTransform t;
  t.scale = 2.0;
  t.translation = {1.0, 0.0, 0.0};
  t.rotation_axis = {0.0, 0.0, 1.0};
  t.rotation_angle = 0.5 * grancal::pi;
  const TriangleMesh m = read_stl(dir / "t.stl", t);
  ASSERT_EQ(m.triangle_count(), 1u);
  // (1,0,0) -> scale (2,0,0) -> translate (3,0,0) -> rotate 90 deg about z (0,3,0).
  const TriangleVertices v = m.triangle_vertices(0);
  EXPECT_NEAR(v[0].x, 0.0, 1e-15);
  EXPECT_NEAR(v[0].y, 3.0, 1e-15);
  EXPECT_NEAR(v[0].z, 0.0, 1e-15);
  // (0,0,1) -> (0,0,2) -> (1,0,2) -> (0,1,2)
  EXPECT_NEAR(v[2].x, 0.0, 1e-15);
  EXPECT_NEAR(v[2].y, 1.0, 1e-15);
  EXPECT_NEAR(v[2].z, 2.0, 1e-15);
}

TEST(Stl, WriteRejectsBadSolidName) {
  ScratchDir dir("name");
  EXPECT_THROW(write_stl(dir / "n.stl", sample_soup(), StlFormat::ascii, "two words"), ParameterError);
}

}  // namespace
}  // namespace grancal::mesh
