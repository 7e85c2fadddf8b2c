// VTK files (io/vtk, io/xml): the input as a PolyData .vtp file and as a .pvd collection.
#include "grancal/core/error.hpp"
#include "grancal/io/vtk.hpp"
#include "seeds.hpp"

namespace grancal::fuzz {

void fuzz_one(std::string_view input) {
  try {
    (void)io::read_snapshot_vtp(as_file(input, "frame.vtp"));
  } catch (const Error&) {
  }
  (void)io::read_pvd(as_file(input, "run.pvd"));
}

std::vector<std::string> fuzz_seeds() {
  io::Snapshot s;
  s.time = 0.25;
  for (int i = 0; i < 4; ++i) {
    s.id.push_back(10 + i);
    s.type.push_back(1 + i % 2);
    s.position.push_back({1e-3 * i, -2e-3 * i, 0.5e-3 * i});
    s.velocity.push_back({0.1 * i, 0.0, -0.1});
    s.omega.push_back({0.0, 1.0 * i, 0.0});
    s.force.push_back({0.0, 0.0, -1e-5});
    s.radius.push_back(5e-4);
  }
  const auto dir = std::filesystem::temp_directory_path() / ("grancal-fuzz-seed-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  io::write_snapshot_vtp(dir / "p.vtp", s);
  const std::vector<Vec3> vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<std::array<int, 3>> triangles = {{0, 1, 2}};
  io::write_mesh_vtp(dir / "w.vtp", io::TriangleMeshView{vertices, triangles}, 0.0);
  io::write_pvd(dir / "run.pvd", {{0.0, "w.vtp", "walls", 1}, {0.25, "p.vtp", "particles", 0}});
  std::vector<std::string> out = {read_bytes(dir / "p.vtp"), read_bytes(dir / "w.vtp"), read_bytes(dir / "run.pvd")};
  std::filesystem::remove_all(dir);
  return out;
}

}  // namespace grancal::fuzz
