// STL files, ASCII and binary (mesh/stl): parse, then load (transform, weld, drop degenerate).
#include "grancal/mesh/drum_mesh.hpp"
#include "grancal/mesh/stl.hpp"
#include "seeds.hpp"

namespace grancal::fuzz {

void fuzz_one(std::string_view input) {
  (void)mesh::parse_stl(input, "fuzz.stl");
  (void)mesh::load_stl(as_file(input, "mesh.stl"));
}

std::vector<std::string> fuzz_seeds() {
  mesh::DrumSpec d;
  d.diameter = 0.048;
  d.depth = 0.025;
  d.segments = 12;
  const mesh::TriangleSoup soup = mesh::make_drum(d, true).shell;
  std::vector<std::string> s;
  for (mesh::StlFormat f : {mesh::StlFormat::ascii, mesh::StlFormat::binary}) {
    const auto p = std::filesystem::temp_directory_path() / ("grancal-fuzz-seed-" + std::to_string(::getpid()) + ".stl");
    mesh::write_stl(p, soup, f);
    s.push_back(read_bytes(p));
    std::filesystem::remove(p);
  }
  return s;
}

}  // namespace grancal::fuzz
