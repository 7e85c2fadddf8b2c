#include "grancal/drum/outputs.hpp"

#include <cmath>
#include <fmt/format.h>
#include <sstream>

#include "grancal/analysis/image.hpp"
#include "grancal/core/atomic_file.hpp"
#include "grancal/core/log.hpp"

namespace grancal::drum {

RunOutputs::RunOutputs(std::filesystem::path dir, const DrumSetup& setup)
    : dir_(std::move(dir)), case_toml_(spec::to_toml(setup.spec)) {}

void RunOutputs::add_series_row(double t, double ke_t, double ke_r, std::int64_t contacts, double torque, double angle_deg) {
  rows_.push_back({t, ke_t, ke_r, contacts, torque, angle_deg});
  if (rows_.size() % 50 == 0) write_series();  // keep the file current for a watching user
}

void RunOutputs::write_series() const {
  std::ostringstream s;
  s << "time_s,kinetic_translational_j,kinetic_rotational_j,contacts,drive_torque_nm,angle_deg\n";
  for (const SeriesRow& r : rows_)
    s << fmt::format("{:.7g},{:.7g},{:.7g},{},{:.7g},{}\n", r.time, r.ke_translational, r.ke_rotational, r.contacts,
                     r.drive_torque, std::isnan(r.angle_deg) ? std::string() : fmt::format("{:.4f}", r.angle_deg));
  write_file_atomically(dir_ / "series.csv", s.str());
}

void RunOutputs::write_walls(const DrumSetup& setup) {
  std::filesystem::create_directories(dir_ / "vtk");
  for (std::size_t k = 0; k < setup.display_meshes.size(); ++k) {
    const mesh::TriangleMesh& m = setup.display_meshes[k];
    std::vector<std::array<int, 3>> tris;
    tris.reserve(m.triangles().size());
    for (const auto& t : m.triangles())
      tris.push_back({static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
    const std::string name = fmt::format("walls_{}.vtp", k);
    io::write_mesh_vtp(dir_ / "vtk" / name, io::TriangleMeshView{m.vertices(), tris}, 0.0);
    pvd_.push_back({0.0, "vtk/" + name, "walls", static_cast<int>(k) + 1});
  }
  write_pvd();
}

void RunOutputs::write_vtk_frame(int index, const io::Snapshot& snapshot) {
  std::filesystem::create_directories(dir_ / "vtk");
  const std::string name = fmt::format("particles_{:05d}.vtp", index);
  io::write_snapshot_vtp(dir_ / "vtk" / name, snapshot);
  pvd_.push_back({snapshot.time, "vtk/" + name, "particles", 0});
  write_pvd();
}

void RunOutputs::write_pvd() const { io::write_pvd(dir_ / "run.pvd", pvd_); }

void RunOutputs::write_frame_image(int index, const io::Snapshot& snapshot, const analysis::FlowAnalyzer& flow) const {
  std::filesystem::create_directories(dir_ / "frames");
  const analysis::AngleMeasurement* angle = flow.samples().empty() ? nullptr : &flow.samples().back().angle;
  analysis::write_cross_section_png(dir_ / "frames" / fmt::format("frame_{:05d}.png", index), snapshot, flow.frame(), angle);
}

void RunOutputs::write_final_snapshot(const io::Snapshot& snapshot, const analysis::FlowAnalyzer& flow) const {
  write_series();
  write_file_atomically(dir_ / "case.toml", case_toml_);
  const analysis::AngleMeasurement* angle = flow.samples().empty() ? nullptr : &flow.samples().back().angle;
  try {
    analysis::write_cross_section_png(dir_ / "snapshot.png", snapshot, flow.frame(), angle);
  } catch (const Error& e) {
    log::warn("snapshot.png not written: {}", e.what());
  }
}

std::filesystem::path RunOutputs::write_summary(const nlohmann::json& summary) const {
  const auto path = dir_ / "summary.json";
  write_file_atomically(path, summary.dump(2) + "\n");
  return path;
}

double RunOutputs::mean_torque(double from_time) const {
  double sum = 0.0;
  int n = 0;
  for (const SeriesRow& r : rows_)
    if (r.time >= from_time) { sum += r.drive_torque; ++n; }
  return n > 0 ? sum / n : 0.0;
}

void RunOutputs::save(BinaryWriter& out) const {
  out.vector(rows_);
  out.value<std::uint64_t>(pvd_.size());
  for (const io::PvdEntry& e : pvd_) {
    out.value(e.time);
    out.string(e.file);
    out.string(e.group);
    out.value(e.part);
  }
}

void RunOutputs::load(BinaryReader& in) {
  rows_ = in.vector<SeriesRow>();
  const auto n = in.value<std::uint64_t>();
  pvd_.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    io::PvdEntry e;
    e.time = in.value<double>();
    e.file = in.string();
    e.group = in.string();
    e.part = in.value<int>();
    pvd_.push_back(e);
  }
}

}  // namespace grancal::drum
