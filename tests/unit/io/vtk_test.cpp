#include "grancal/io/vtk.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

#include "grancal/core/error.hpp"
#include "grancal/io/xml.hpp"
#include "test_dir.hpp"

namespace grancal::io {
namespace {

Snapshot sample(bool with_extras) {
  Snapshot s;
  s.time = 1.25;
  for (int i = 0; i < 5; ++i) {
    const double d = i;
    s.id.push_back(100 + i);
    s.type.push_back(1 + i % 2);
    s.position.push_back({0.1 * d, -0.2 * d, 1e-3 / 3.0 * d});
    s.velocity.push_back({d, 2 * d, -d});
    s.radius.push_back(0.00053 * (1 + 0.1 * d));
    if (with_extras) {
      s.omega.push_back({-d, 0.5, 3});
      s.force.push_back({1e-6 * d, 0, -9.81e-6});
    }
  }
  return s;
}

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class VtkFormats : public ::testing::TestWithParam<VtkFormat> {};

TEST_P(VtkFormats, SnapshotRoundTripsExactly) {
  testing::TempDir dir("vtk_rt");
  const Snapshot s = sample(true);
  const auto path = dir.path() / "p.vtp";
  write_snapshot_vtp(path, s, GetParam());
  const Snapshot r = read_snapshot_vtp(path);
  // %.17g printing round-trips IEEE doubles exactly; binary holds the bytes themselves.
  EXPECT_EQ(r.time, s.time);
  EXPECT_EQ(r.id, s.id);
  EXPECT_EQ(r.type, s.type);
  EXPECT_EQ(r.radius, s.radius);
  ASSERT_EQ(r.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(r.position[i], s.position[i]);
    EXPECT_EQ(r.velocity[i], s.velocity[i]);
    EXPECT_EQ(r.omega[i], s.omega[i]);
    EXPECT_EQ(r.force[i], s.force[i]);
  }
  const std::string text = read_all(path);
  EXPECT_NE(text.find("Name=\"angular_velocity\""), std::string::npos);
  EXPECT_NE(text.find("<Verts>"), std::string::npos);
  EXPECT_EQ(text.find("format=\"appended\"") != std::string::npos, GetParam() == VtkFormat::binary);
}

INSTANTIATE_TEST_SUITE_P(Vtk, VtkFormats, ::testing::Values(VtkFormat::binary, VtkFormat::ascii));

// More than one 32 KiB compression block per array (5000 points x 24 bytes = 117 kB), and
// the binary file much smaller than the ASCII one.
TEST(Vtk, LargeBinarySnapshotSpansBlocksAndIsSmaller) {
  testing::TempDir dir("vtk_big");
  Snapshot s;
  for (int i = 0; i < 5000; ++i) {
    s.id.push_back(i);
    s.type.push_back(1);
    s.position.push_back({1e-3 * std::sin(0.1 * i), 1e-3 * (i % 17), 2e-4 * std::cos(0.37 * i)});
    s.velocity.push_back({0.01 * std::cos(i), 0, 0.02 * std::sin(i)});
    s.radius.push_back(5e-4);
  }
  write_snapshot_vtp(dir.path() / "b.vtp", s, VtkFormat::binary);
  write_snapshot_vtp(dir.path() / "a.vtp", s, VtkFormat::ascii);
  const Snapshot r = read_snapshot_vtp(dir.path() / "b.vtp");
  ASSERT_EQ(r.size(), s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_EQ(r.position[i], s.position[i]) << i;
    ASSERT_EQ(r.velocity[i], s.velocity[i]) << i;
  }
  const auto binary = std::filesystem::file_size(dir.path() / "b.vtp"), ascii = std::filesystem::file_size(dir.path() / "a.vtp");
  std::printf("[ info ] 5000 particles: binary %ju bytes, ascii %ju bytes (%.1fx)\n", static_cast<std::uintmax_t>(binary),
              static_cast<std::uintmax_t>(ascii), static_cast<double>(ascii) / static_cast<double>(binary));
  EXPECT_LT(binary, ascii / 2);
}

TEST(Vtk, CorruptCompressedDataIsAnError) {
  testing::TempDir dir("vtk_corrupt");
  const auto good = dir.path() / "p.vtp";
  write_snapshot_vtp(good, sample(true), VtkFormat::binary);
  std::string bytes = read_all(good);
  const std::size_t data = bytes.find("   _");
  ASSERT_NE(data, std::string::npos);
  // the first array's first compressed block starts after its 4-word header
  for (std::size_t k = data + 4 + 32 + 2; k < data + 4 + 32 + 12; ++k) bytes[k] = static_cast<char>(bytes[k] ^ 0x5a);
  const auto bad = dir.write("bad.vtp", bytes);
  EXPECT_THROW(read_snapshot_vtp(bad), Error);
  std::string truncated = read_all(good);
  truncated.resize(data + 40);
  EXPECT_THROW(read_snapshot_vtp(dir.write("short.vtp", truncated)), Error);
}

TEST(Vtk, OptionalArraysStayAbsent) {
  testing::TempDir dir("vtk_opt");
  const auto path = dir.path() / "p.vtp";
  write_snapshot_vtp(path, sample(false));
  const Snapshot r = read_snapshot_vtp(path);
  EXPECT_FALSE(r.has_omega());
  EXPECT_FALSE(r.has_force());
  EXPECT_EQ(r.size(), 5u);
}

TEST(Vtk, CountMismatchIsReportedWithLine) {
  testing::TempDir dir("vtk_bad");
  const auto good = dir.path() / "p.vtp";
  write_snapshot_vtp(good, sample(false));
  std::string text = read_all(good);
  const auto at = text.find("NumberOfPoints=\"5\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 18, "NumberOfPoints=\"6\"");
  const auto bad = dir.write("bad.vtp", text);
  try {
    read_snapshot_vtp(bad);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, bad.string());
    EXPECT_GT(e.where().line, 1);
    EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos) << e.what();
  }
}

TEST(Vtk, MissingRadiusAndBrokenXmlAreErrors) {
  testing::TempDir dir("vtk_bad2");
  const auto no_radius = dir.write("a.vtp",
                                   "<VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"1\">\n"
                                   "<Points><DataArray NumberOfComponents=\"3\" format=\"ascii\">0 0 0</DataArray></Points>\n"
                                   "</Piece></PolyData></VTKFile>\n");
  EXPECT_THROW(read_snapshot_vtp(no_radius), InputError);
  const auto broken = dir.write("b.vtp", "<VTKFile type=\"PolyData\">\n<PolyData>\n</VTKFile>\n");
  try {
    read_snapshot_vtp(broken);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3);  // the mismatched closing tag
  }
}

TEST(Vtk, MeshAndCollection) {
  testing::TempDir dir("vtk_pvd");
  const std::vector<Vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<std::array<int, 3>> t = {{0, 1, 2}};
  write_mesh_vtp(dir.path() / "m.vtp", {v, t});
  const std::string mesh = read_all(dir.path() / "m.vtp");
  EXPECT_NE(mesh.find("NumberOfPolys=\"1\""), std::string::npos);
  const std::vector<std::array<int, 3>> bad = {{0, 1, 3}};
  EXPECT_THROW(write_mesh_vtp(dir.path() / "x.vtp", {v, bad}), Error);

  write_pvd(dir.path() / "run.pvd", {{0.5, "p_1.vtp", "particles", 0}, {0.5, "m_1.vtp", "mesh", 1}, {1.0, "p_2.vtp", "particles", 0}});
  const auto entries = read_pvd(dir.path() / "run.pvd");
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_DOUBLE_EQ(entries[2].time, 1.0);
  EXPECT_EQ(entries[1].group, "mesh");
  EXPECT_EQ(entries[1].part, 1);
  EXPECT_EQ(entries[0].file, (dir.path() / "p_1.vtp").string());
}

// A .pvd nested a million levels deep overflowed the stack of the recursive parser (a
// segfault, issue #16); it is refused as malformed XML with its file and line.
TEST(Vtk, ADeeplyNestedPvdIsRefusedNotACrash) {
  testing::TempDir dir("vtk_deep");
  std::string text = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\">\n";
  for (int k = 0; k < 1000000; ++k) text += "<a>";
  const auto p = dir.write("deep.pvd", text);
  try {
    read_pvd(p);
    ADD_FAILURE() << "read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("nested deeper than"), std::string::npos) << e.what();
  }
}

TEST(Vtk, NestingAsDeepAsTheLimitIsRead) {
  testing::TempDir dir("vtk_limit");
  std::string text = "<VTKFile type=\"Collection\"><Collection/>";
  for (int k = 2; k < xml::max_depth; ++k) text += "<a>";
  for (int k = 2; k < xml::max_depth; ++k) text += "</a>";
  text += "</VTKFile>";
  EXPECT_TRUE(read_pvd(dir.write("limit.pvd", text)).empty());
}

}  // namespace
}  // namespace grancal::io
