// Engine state checkpoints: a round trip is exact, and a damaged or inconsistent state is
// refused with the file's name instead of being followed into a crash (issue #16).
#include "grancal/sim/checkpoint.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <string>

#include "grancal/core/error.hpp"
#include "grancal/sim/step.hpp"

using namespace grancal;

namespace {

Model model() {
  SceneSpec s;
  s.materials = {{"glass", 2500.0, 1e7, 0.25, false}, {"wall", 0.0, 1e7, 0.25, true}};
  s.pairs = {{0, 0, {0.5, 0.5, 0.1}}, {0, 1, {0.5, 0.5, 0.1}}};
  s.dt = 1e-5;
  s.neighbor.skin = 1e-3;
  s.planes.push_back(PlaneWall{{}, {0.0, 0.0, 1.0}, 1, {}});
  return compile_model(s);
}

// Three touching spheres resting on a plane, stepped so that the pair list and the
// histories are filled.
State touching_state(const Model& m) {
  State s;
  s.particles.add(0, 5e-3, 2500.0, {0.0, 0.0, 4.99e-3});
  s.particles.add(0, 5e-3, 2500.0, {9.99e-3, 0.0, 4.99e-3});
  s.particles.add(0, 5e-3, 2500.0, {5e-3, 8.6e-3, 4.99e-3});
  run_steps(m, s, 20);
  return s;
}

std::string bytes_of(const State& s) {
  std::ostringstream out;
  BinaryWriter w(out);
  write_state(w, s);
  w.checksum();
  return out.str();
}

// The message read_state (and check_state) refuse `bytes` with; "" when accepted.
std::string refusal(const Model& m, const std::string& bytes) {
  std::istringstream in(bytes);
  BinaryReader r(in, "cp.bin");
  State s;
  try {
    read_state(r, s);
    check_state(m, s, "cp.bin");
    r.check_checksum();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Checkpoint, RoundTripIsExact) {
  const Model m = model();
  const State s = touching_state(m);
  ASSERT_GT(s.pairs.entries(), 0);
  std::istringstream in(bytes_of(s));
  BinaryReader r(in, "cp.bin");
  State back;
  read_state(r, back);
  r.check_checksum();
  EXPECT_EQ(back.particles.x, s.particles.x);
  EXPECT_EQ(back.pairs.partner, s.pairs.partner);
  EXPECT_EQ(back.step, s.step);
}

TEST(Checkpoint, APairIndexOutsideTheParticlesIsRefused) {
  const Model m = model();
  State s = touching_state(m);
  ASSERT_GT(s.pairs.entries(), 0);
  s.pairs.partner[0] = 1000000;  // was followed into memory far past the arrays
  const std::string e = refusal(m, bytes_of(s));
  EXPECT_NE(e.find("cp.bin: damaged state: pair 0 names particle 1000000 of 3"), std::string::npos) << e;
}

TEST(Checkpoint, APairRowPastTheListIsRefused) {
  const Model m = model();
  State s = touching_state(m);
  s.pairs.offset.back() += 5;
  const std::string e = refusal(m, bytes_of(s));
  EXPECT_NE(e.find("pair list"), std::string::npos) << e;
}

TEST(Checkpoint, ATypeOutsideTheModelIsRefused) {
  const Model m = model();
  State s = touching_state(m);
  s.particles.type[1] = 7;
  EXPECT_NE(refusal(m, bytes_of(s)).find("particle 1 has type 7"), std::string::npos);
  s.particles.type[1] = 1;  // the wall's type
  EXPECT_NE(refusal(m, bytes_of(s)).find("not a particle type"), std::string::npos);
}

TEST(Checkpoint, WallHistoriesOfTheWrongSizeAreRefused) {
  const Model m = model();
  State s = touching_state(m);
  ASSERT_FALSE(s.neighbor.dirty);
  s.wall_history.pop_back();
  s.wall_touching.pop_back();
  EXPECT_NE(refusal(m, bytes_of(s)).find("wall histories"), std::string::npos);
}

TEST(Checkpoint, AFlippedByteFailsTheChecksum) {
  const Model m = model();
  std::string b = bytes_of(touching_state(m));
  b[b.size() - 20] = static_cast<char>(b[b.size() - 20] ^ 0x40);  // inside the wall loads
  EXPECT_NE(refusal(m, b).find("checksum mismatch"), std::string::npos);
}

TEST(Checkpoint, ACutFileIsRefusedAsTruncated) {
  const Model m = model();
  const std::string b = bytes_of(touching_state(m));
  EXPECT_NE(refusal(m, b.substr(0, b.size() / 2)).find("damaged file"), std::string::npos);
}

TEST(Checkpoint, AnArrayLengthPastTheFileIsRefusedBeforeAllocating) {
  const Model m = model();
  std::string b = bytes_of(touching_state(m));
  // the particle id array's length follows magic, version, time, step and next id
  const std::size_t at = 4 + 4 + 8 + 8 + 8;
  const std::uint64_t huge = std::uint64_t{1} << 40;
  std::memcpy(b.data() + at, &huge, sizeof huge);
  EXPECT_NE(refusal(m, b).find("longer than the"), std::string::npos);
}

}  // namespace
