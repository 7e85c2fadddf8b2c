// Engine state checkpoints (sim/checkpoint): read, check against a model, check the checksum.
#include <sstream>

#include "grancal/sim/checkpoint.hpp"
#include "grancal/sim/step.hpp"
#include "seeds.hpp"

namespace grancal::fuzz {
namespace {

const Model& model() {
  static const Model m = [] {
    SceneSpec s;
    s.materials = {{"glass", 2500.0, 1e7, 0.25, false}, {"wall", 0.0, 1e7, 0.25, true}};
    s.pairs = {{0, 0, {0.5, 0.5, 0.1}}, {0, 1, {0.5, 0.5, 0.1}}};
    s.dt = 1e-5;
    s.neighbor.skin = 1e-3;
    s.planes.push_back(PlaneWall{{}, {0.0, 0.0, 1.0}, 1, {}});
    return compile_model(s);
  }();
  return m;
}

}  // namespace

void fuzz_one(std::string_view input) {
  std::istringstream in{std::string(input)};
  BinaryReader r(in, "checkpoint.bin");
  State s;
  read_state(r, s);
  check_state(model(), s, "checkpoint.bin");
  r.check_checksum();
}

std::vector<std::string> fuzz_seeds() {
  State s;
  s.particles.add(0, 5e-3, 2500.0, {0.0, 0.0, 4.99e-3});
  s.particles.add(0, 5e-3, 2500.0, {9.99e-3, 0.0, 4.99e-3});
  s.particles.add(0, 5e-3, 2500.0, {5e-3, 8.6e-3, 4.99e-3});
  run_steps(model(), s, 20);
  std::ostringstream out;
  BinaryWriter w(out);
  write_state(w, s);
  w.checksum();
  return {out.str()};
}

}  // namespace grancal::fuzz
