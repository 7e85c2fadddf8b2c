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
