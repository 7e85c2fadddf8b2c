// LIGGGHTS dump custom files (io/liggghts_dump).
#include "grancal/io/liggghts_dump.hpp"
#include "seeds.hpp"

namespace grancal::fuzz {

void fuzz_one(std::string_view input) { (void)io::read_liggghts_dump(as_file(input, "dump"), 1e-5); }

std::vector<std::string> fuzz_seeds() {
  const std::string step = "ITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff ff\n-0.026 0.026\n-0.0135 0.0135\n-0.026 0.026\n"
                           "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz fx fy fz radius\n"
                           "7 1 0 0 -0.01 0.01 0 0 0 0 1 0 0 -1e-5 0.001\n"
                           "3 1 0.002 -0.004 -0.009 0 0 -0.02 0 0 0 0 0 0 0.001\n"
                           "12 2 -0.003 0.004 -0.0095 0 0 0 0 0 0 0 0 0 0.0012\n";
  return {"ITEM: TIMESTEP\n0\n" + step, "ITEM: TIMESTEP\n0\n" + step + "ITEM: TIMESTEP\n1000\n" + step,
          "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z radius\n1 0 0 0 0.1\n"};
}

}  // namespace grancal::fuzz
