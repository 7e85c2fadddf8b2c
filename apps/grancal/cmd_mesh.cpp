// grancal mesh: inspect STL files and generate drum meshes.
//   grancal mesh info FILE
//   grancal mesh drum --diameter D --depth L [--segments N] [--axis x|y|z] [--open-front] [--ascii] -o FILE
#include <filesystem>
#include <fmt/format.h>
#include <memory>
#include <string>

#include "commands.hpp"
#include "grancal/mesh/drum_mesh.hpp"
#include "grancal/mesh/stl.hpp"

namespace grancal::cli {

namespace {

struct MeshInfoOptions {
  std::string file;
};

void run_mesh_info(const MeshInfoOptions& o) {
  const mesh::LoadedStl loaded = mesh::load_stl(o.file);
  const mesh::TriangleMesh& m = loaded.mesh;
  const mesh::Aabb box = m.bounding_box();
  fmt::print("file: {}\n", o.file);
  fmt::print("format: {}\n", mesh::to_string(loaded.format));
  fmt::print("triangles: {}\n", m.triangle_count());
  fmt::print("degenerate triangles dropped: {}\n", m.degenerate_dropped());
  fmt::print("vertices (welded): {}\n", m.vertex_count());
  fmt::print("edges: {}\n", m.edge_count());
  fmt::print("bounding box min: {} {} {}\n", box.lo.x, box.lo.y, box.lo.z);
  fmt::print("bounding box max: {} {} {}\n", box.hi.x, box.hi.y, box.hi.z);
  fmt::print("closed: {}\n", m.is_closed() ? "yes" : "no");
  fmt::print("boundary edges: {}\n", m.boundary_edge_count());
  fmt::print("non-manifold edges: {}\n", m.non_manifold_edge_count());
  fmt::print("consistently oriented: {}\n", m.is_consistently_oriented() ? "yes" : "no");
}

struct MeshDrumOptions {
  double diameter = 0.0;
  double depth = 0.0;
  int segments = 0;
  int axial_divisions = 0;
  int radial_rings = 0;
  std::string axis = "y";
  bool open_front = false;
  bool ascii = false;
  std::string output;
};

std::filesystem::path front_plate_path(const std::filesystem::path& p) {
  std::filesystem::path front = p;
  front.replace_filename(p.stem().string() + "_front" + p.extension().string());
  return front;
}

mesh::Axis parse_axis(const std::string& s) {
  if (s == "x") return mesh::Axis::x;
  if (s == "z") return mesh::Axis::z;
  return mesh::Axis::y;
}

void run_mesh_drum(const MeshDrumOptions& o) {
  mesh::DrumSpec spec;
  spec.diameter = o.diameter;
  spec.depth = o.depth;
  spec.axis = parse_axis(o.axis);
  spec.segments = o.segments;
  spec.axial_divisions = o.axial_divisions;
  spec.radial_rings = o.radial_rings;
  const mesh::DrumMeshes drum = mesh::make_drum(spec, o.open_front);
  const auto format = o.ascii ? mesh::StlFormat::ascii : mesh::StlFormat::binary;
  const std::filesystem::path out = o.output;
  mesh::write_stl(out, drum.shell, format, "drum");
  fmt::print("{} ({} triangles: {}; normals point into the drum)\n", out.string(), drum.shell.size(),
             o.open_front ? "side and back disc" : "closed drum");
  if (o.open_front) {
    const std::filesystem::path front = front_plate_path(out);
    mesh::write_stl(front, drum.front, format, "front");
    fmt::print("{} ({} triangles: front plate)\n", front.string(), drum.front.size());
  }
}

}  // namespace

void add_mesh_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("mesh", "Inspect STL meshes and generate drum meshes");
  cmd->require_subcommand(1);

  auto info = std::make_shared<MeshInfoOptions>();
  CLI::App* info_cmd = cmd->add_subcommand("info", "Report an STL file's triangle count, bounding box and closedness");
  info_cmd->add_option("file", info->file, "STL file (ASCII or binary, detected from the content)")->required();
  info_cmd->callback([info] { run_mesh_info(*info); });

  auto drum = std::make_shared<MeshDrumOptions>();
  CLI::App* drum_cmd = cmd->add_subcommand("drum", "Write a drum (cylinder and end discs, centred on the origin) as STL");
  drum_cmd->add_option("--diameter", drum->diameter, "drum diameter [m]")->required();
  drum_cmd->add_option("--depth", drum->depth, "drum depth along its axis [m]")->required();
  drum_cmd->add_option("--segments", drum->segments,
                       fmt::format("segments around the circumference (default {}: inscribed radius within 0.1% of D/2)",
                                   mesh::default_drum_segments()));
  drum_cmd->add_option("--axial-divisions", drum->axial_divisions, "rings along the side (default: about one segment length each)");
  drum_cmd->add_option("--radial-rings", drum->radial_rings, "rings on each disc (default: about one segment length each)");
  drum_cmd->add_option("--axis", drum->axis, "drum axis")->check(CLI::IsMember({"x", "y", "z"}))->capture_default_str();
  drum_cmd->add_flag("--open-front", drum->open_front,
                     "write the side and back disc to FILE and the front plate (at -depth/2) to FILE_front");
  drum_cmd->add_flag("--ascii", drum->ascii, "write ASCII STL (default binary)");
  drum_cmd->add_option("-o,--output", drum->output, "output STL file")->required();
  drum_cmd->callback([drum] { run_mesh_drum(*drum); });
}

}  // namespace grancal::cli
