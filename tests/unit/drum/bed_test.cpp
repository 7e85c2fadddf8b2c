#include "grancal/drum/bed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fmt/format.h>
#include <fstream>

#include "drum_test_util.hpp"
#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::drum {
namespace {

using testing::small_setup;
using testing::TempDir;

struct DumpAtom {
  std::int64_t id;
  int type;
  Vec3 x, v;
  double radius;
};

// A LIGGGHTS `dump custom ... id type x y z vx vy vz radius` file (the columns of
// in.sugar_drum's write_dump), one block per timestep.
void write_dump(const std::filesystem::path& path, const std::vector<std::vector<DumpAtom>>& steps) {
  std::ofstream out(path);
  for (std::size_t k = 0; k < steps.size(); ++k) {
    out << "ITEM: TIMESTEP\n" << 1000 * k << "\nITEM: NUMBER OF ATOMS\n" << steps[k].size() << "\n";
    out << "ITEM: BOX BOUNDS ff ff ff\n-0.026 0.026\n-0.0135 0.0135\n-0.026 0.026\n";
    out << "ITEM: ATOMS id type x y z vx vy vz radius\n";
    for (const DumpAtom& a : steps[k])
      out << fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", a.id, a.type, a.x.x, a.x.y,
                         a.x.z, a.v.x, a.v.y, a.v.z, a.radius);
  }
}

// The small drum: radius 12 mm, depth 12 mm, axis y through the origin.
const std::vector<DumpAtom> bed_atoms = {{7, 1, {0.0, 0.0, -0.010}, {0.01, 0.0, 0.0}, 0.001},
                                         {3, 1, {0.002, -0.004, -0.009}, {0.0, 0.0, -0.02}, 0.001},
                                         {12, 1, {-0.003, 0.004, -0.0095}, {0.0, 0.0, 0.0}, 0.0012}};

TEST(DrumBed, LastStepOfALiggghtsDumpIsTheBed) {
  const DrumSetup s = small_setup();
  TempDir dir("dumpbed");
  std::vector<DumpAtom> earlier = bed_atoms;
  for (DumpAtom& a : earlier) a.x.z += 0.001;  // the first step must not be used
  write_dump(dir.path() / "dump.settled", {earlier, bed_atoms});
  State state;
  read_bed(dir.path() / "dump.settled", s, state);
  const ParticleStore& p = state.particles;
  ASSERT_EQ(p.id.size(), bed_atoms.size());
  for (std::size_t i = 0; i < p.id.size(); ++i) {
    const auto it = std::find_if(bed_atoms.begin(), bed_atoms.end(), [&](const DumpAtom& a) { return a.id == p.id[i]; });
    ASSERT_NE(it, bed_atoms.end()) << "id " << p.id[i];
    EXPECT_EQ(p.x[i], it->x);
    EXPECT_EQ(p.v[i], it->v);
    EXPECT_EQ(p.w[i], Vec3{});  // no omega columns: at rest
    EXPECT_EQ(p.radius[i], it->radius);
    EXPECT_EQ(s.type_names.at(static_cast<std::size_t>(p.type[i])), "particle");
    const double volume = 4.0 / 3.0 * pi * it->radius * it->radius * it->radius;
    EXPECT_NEAR(p.mass[i], 1570.0 * volume, 1e-12 * p.mass[i]);  // density from the case
  }
}

// The message read_bed refuses the dump of `atoms` with ("" if it accepts it).
std::string refusal(const DrumSetup& s, const std::filesystem::path& path, const std::vector<DumpAtom>& atoms) {
  write_dump(path, {atoms});
  State state;
  try {
    read_bed(path, s, state);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(DrumBed, DumpWithAnUnknownTypeOrAnAtomOutsideTheDrumIsRefused) {
  const DrumSetup s = small_setup();
  TempDir dir("dumpbad");
  std::vector<DumpAtom> two_types = bed_atoms;
  two_types[1].type = 2;  // the case has one particle type
  const std::string type_error = refusal(s, dir.path() / "types", two_types);
  EXPECT_NE(type_error.find("atom 3 has LIGGGHTS type 2"), std::string::npos) << type_error;

  std::vector<DumpAtom> outside = bed_atoms;
  outside[2].x = {0.0, 0.0, -0.0125};  // beyond the 12 mm radius
  const std::string outside_error = refusal(s, dir.path() / "outside", outside);
  EXPECT_NE(outside_error.find("atom 12"), std::string::npos) << outside_error;
  EXPECT_NE(outside_error.find("outside the case's drum"), std::string::npos) << outside_error;
}

}  // namespace
}  // namespace grancal::drum

#include "grancal/core/binary_io.hpp"

namespace grancal::drum {
namespace {

// The particles of a bed file, written field by field so that a test can damage them.
struct BedArrays {
  std::vector<ParticleId> id;
  std::vector<int> type;
  std::vector<double> radius;
  std::vector<Vec3> x, v, w;
};

BedArrays good_bed() {
  BedArrays b;
  for (std::size_t k = 0; k < bed_atoms.size(); ++k) {
    b.id.push_back(static_cast<ParticleId>(bed_atoms[k].id));
    b.type.push_back(0);  // the small case's particle type
    b.radius.push_back(0.001);
    b.x.push_back(bed_atoms[k].x);
    b.v.push_back({});
    b.w.push_back({});
  }
  return b;
}

// Writes `b` in the format of write_bed (drum/bed.cpp), version 2 with its checksum.
void write_arrays(const std::filesystem::path& path, const DrumSetup& s, const BedArrays& b) {
  std::ofstream out(path, std::ios::binary);
  BinaryWriter w(out);
  w.value(std::uint32_t{0x47434244});
  w.value(std::uint32_t{2});
  w.value(s.drum_radius);
  w.value(s.drum_depth);
  w.value(static_cast<std::uint64_t>(s.type_names.size()));
  for (const std::string& t : s.type_names) w.string(t);
  w.vector(b.id); w.vector(b.type); w.vector(b.radius); w.vector(b.x); w.vector(b.v); w.vector(b.w);
  w.checksum();
}

std::string bed_refusal(const DrumSetup& s, const std::filesystem::path& path, const BedArrays& b) {
  write_arrays(path, s, b);
  State state;
  try {
    read_bed(path, s, state);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(DrumBedDamaged, ABedWrittenByWriteBedReadsBack) {
  const DrumSetup s = small_setup();
  TempDir dir("bedok");
  EXPECT_EQ(bed_refusal(s, dir.path() / "ok.bin", good_bed()), "");
}

TEST(DrumBedDamaged, ArraysOfDisagreeingLengthsAreRefusedNotRead) {
  const DrumSetup s = small_setup();
  TempDir dir("bedlen");
  BedArrays b = good_bed();
  b.x.pop_back();  // an id without a position: reading it crashed (issue #16)
  const std::string e = bed_refusal(s, dir.path() / "short.bin", b);
  EXPECT_NE(e.find("arrays disagree"), std::string::npos) << e;
}

TEST(DrumBedDamaged, AFlippedByteFailsTheChecksum) {
  const DrumSetup s = small_setup();
  TempDir dir("bedflip");
  const auto path = dir.path() / "flip.bin";
  write_arrays(path, s, good_bed());
  std::fstream f(path, std::ios::binary | std::ios::in | std::ios::out);
  f.seekp(-30, std::ios::end);  // inside the angular velocities
  f.put('\x7f');
  f.close();
  State state;
  try {
    read_bed(path, s, state);
    ADD_FAILURE() << "a damaged bed was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
}

TEST(DrumBedDamaged, AnImplausibleLengthIsRefusedBeforeAllocating) {
  const DrumSetup s = small_setup();
  TempDir dir("bedhuge");
  const auto path = dir.path() / "huge.bin";
  {
    std::ofstream out(path, std::ios::binary);
    BinaryWriter w(out);
    w.value(std::uint32_t{0x47434244});
    w.value(std::uint32_t{2});
    w.value(s.drum_radius);
    w.value(s.drum_depth);
    w.value(static_cast<std::uint64_t>(s.type_names.size()));
    for (const std::string& t : s.type_names) w.string(t);
    w.value(std::uint64_t{1} << 31);  // 2^31 ids in a file of a hundred bytes
  }
  State state;
  try {
    read_bed(path, s, state);
    ADD_FAILURE() << "a damaged bed was read";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("longer than the"), std::string::npos) << e.what();
  }
}

TEST(DrumBedDamaged, AFolderIsNotReportedAsATruncatedFile) {
  const DrumSetup s = small_setup();
  TempDir dir("beddir");
  State state;
  try {
    read_bed(dir.path(), s, state);
    ADD_FAILURE() << "a folder was read as a bed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
}

TEST(DrumBedChecked, ABedOfParticlesFarSmallerThanTheCasesIsRefused) {
  // the timestep comes from the case's 1 mm radius: 0.1 mm particles would be stepped 10x too coarsely
  const DrumSetup s = small_setup();
  TempDir dir("bedsmall");
  BedArrays b = good_bed();
  b.radius.assign(b.radius.size(), 0.0001);
  const std::string e = bed_refusal(s, dir.path() / "small.bin", b);
  EXPECT_NE(e.find("timestep is computed from the case's radii"), std::string::npos) << e;
  std::vector<DumpAtom> atoms = bed_atoms;
  for (DumpAtom& a : atoms) a.radius = 0.0001;
  const std::string d = refusal(s, dir.path() / "small.dump", atoms);
  EXPECT_NE(d.find("timestep is computed from the case's radii"), std::string::npos) << d;
}

TEST(DrumBedChecked, CoincidentParticlesAreRefused) {
  const DrumSetup s = small_setup();
  TempDir dir("bedsame");
  BedArrays b = good_bed();
  b.x[1] = b.x[0];
  const std::string e = bed_refusal(s, dir.path() / "same.bin", b);
  EXPECT_NE(e.find("overlap"), std::string::npos) << e;
  std::vector<DumpAtom> atoms = bed_atoms;
  atoms[2].x = atoms[0].x;
  const std::string d = refusal(s, dir.path() / "same.dump", atoms);
  EXPECT_NE(d.find("particles 7 and 12 overlap"), std::string::npos) << d;
}

TEST(DrumBedChecked, AnEmptyBedIsRefused) {
  const DrumSetup s = small_setup();
  TempDir dir("bedempty");
  const std::string e = bed_refusal(s, dir.path() / "empty.bin", BedArrays{});
  EXPECT_NE(e.find("holds no particle"), std::string::npos) << e;
}

TEST(DrumBedChecked, ABinaryBedWithAParticleOutsideTheDrumIsRefused) {
  const DrumSetup s = small_setup();
  TempDir dir("bedout");
  BedArrays b = good_bed();
  b.x[2] = {0.0, 0.0, -0.05};  // 50 mm from the axis of a 12 mm drum
  const std::string e = bed_refusal(s, dir.path() / "out.bin", b);
  EXPECT_NE(e.find("outside the case's drum"), std::string::npos) << e;
}

}  // namespace
}  // namespace grancal::drum
