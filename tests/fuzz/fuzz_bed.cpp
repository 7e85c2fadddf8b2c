// Settled beds (drum/bed): grancal's binary beds and LIGGGHTS dumps, read against the tiny case.
#include "grancal/drum/bed.hpp"
#include "seeds.hpp"
#include "tiny_drum.hpp"

namespace grancal::fuzz {
void fuzz_one(std::string_view input) {
  State state;
  drum::read_bed(as_file(input, "bed.bin"), tiny_setup(), state);
}

std::vector<std::string> fuzz_seeds() {
  State s;
  s.particles.add(0, 0.001, 1570.0, {0.0, 0.0, -0.010});
  s.particles.add(0, 0.001, 1570.0, {0.002, -0.004, -0.009}, {0.0, 0.0, -0.02});
  s.particles.add(0, 0.0011, 1570.0, {-0.003, 0.004, -0.0095}, {}, {1.0, 0.0, 0.0});
  const auto p = std::filesystem::temp_directory_path() / ("grancal-fuzz-seed-" + std::to_string(::getpid()) + ".bin");
  drum::write_bed(p, tiny_setup(), s);
  std::vector<std::string> out = {read_bytes(p)};
  std::filesystem::remove(p);
  out.push_back("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n-0.012 0.012\n-0.006 0.006\n"
                "-0.012 0.012\nITEM: ATOMS id type x y z vx vy vz radius\n1 1 0.0 0.0 -0.009 0 0 0 0.001\n"
                "2 1 0.003 0.0 -0.009 0 0 0 0.001\n");
  return out;
}

}  // namespace grancal::fuzz
