// `grancal paraview DIR`: (re)writes DIR/paraview.py for a run folder and opens it in
// ParaView when `paraview` is on the PATH (otherwise says how to open it).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <memory>

#include "commands.hpp"
#include "grancal/core/error.hpp"
#include "grancal/drum/paraview_script.hpp"
#include "grancal/spec/case.hpp"

namespace grancal::cli {

namespace {

namespace fs = std::filesystem;

Vec3 axis_vector(spec::Axis a) {
  if (a == spec::Axis::x) return {1, 0, 0};
  if (a == spec::Axis::y) return {0, 1, 0};
  return {0, 0, 1};
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::string dirs = path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = dirs.find(':', start);
    const fs::path candidate = fs::path(dirs.substr(start, end == std::string::npos ? std::string::npos : end - start)) / program;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) return true;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return false;
}

void run_paraview(const fs::path& dir, bool open) {
  if (!fs::is_directory(dir)) throw Error("'" + dir.string() + "' is not a run folder");
  if (!fs::exists(dir / "case.toml")) throw Error("'" + dir.string() + "' has no case.toml: not a grancal run folder");
  if (!fs::exists(dir / "vtk" / "particles.pvd"))
    throw Error(fmt::format("'{}' has no VTK frames (vtk/particles.pvd): run the case with output.vtk_interval_s > 0, "
                            "e.g. --set output.vtk_interval_s=0.05",
                            dir.string()));
  const spec::CaseSpec c = spec::load_case(dir / "case.toml");
  drum::ParaviewView view;
  view.center = c.drum.center_m;
  view.axis = axis_vector(c.drum.axis);
  const Vec3 g = c.gravity.acceleration_m_s2;
  const Vec3 across = g - view.axis * dot(g, view.axis);
  view.up = norm(across) > 0 ? normalized(across) * -1.0 : Vec3{0, 0, 1};
  view.radius = c.drum.radius_m();
  drum::write_paraview_script(dir, view);
  const fs::path script = dir / "paraview.py";
  std::printf("wrote %s\n", script.string().c_str());
  if (open && on_path("paraview")) {
    const std::string command = fmt::format("paraview --script='{}'", script.string());
    std::printf("running: %s\n", command.c_str());
    if (std::system(command.c_str()) != 0) throw Error("paraview failed: " + command);
  } else {
    std::printf("open it with:  paraview --script=%s   (Debian package paraview)\n", script.string().c_str());
  }
}

}  // namespace

void add_paraview_command(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto no_open = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("paraview", "Write DIR/paraview.py (spheres at their radius, coloured by speed, drum cut "
                                                 "open) and open the run in ParaView if it is installed");
  cmd->add_option("DIR", *dir, "run folder with VTK frames")->required();
  cmd->add_flag("--no-open", *no_open, "only write the script");
  cmd->callback([dir, no_open] { run_paraview(*dir, !*no_open); });
}

}  // namespace grancal::cli
