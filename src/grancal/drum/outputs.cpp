#include "grancal/drum/outputs.hpp"

#include <cmath>
#include <fmt/format.h>
#include <sstream>

#include "grancal/analysis/flow_output.hpp"
#include "grancal/analysis/angle_plot.hpp"
#include "grancal/analysis/image.hpp"
#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"
#include "grancal/drum/paraview_script.hpp"
#include "grancal/mesh/motion.hpp"

namespace grancal::drum {

RunOutputs::RunOutputs(std::filesystem::path dir, const DrumSetup& setup)
    : dir_(std::move(dir)), case_toml_(spec::to_toml(setup.spec)), case_name_(setup.spec.info.name),
      rpm_(setup.spec.rotation.speed_rpm), vtk_format_(setup.spec.output.vtk_ascii ? io::VtkFormat::ascii : io::VtkFormat::binary),
      meshes_(setup.display_meshes), motions_(setup.display_motions) {
  const Vec3 g_across = setup.gravity - setup.axis * dot(setup.gravity, setup.axis);
  view_ = {setup.center, setup.axis, norm(g_across) > 0 ? normalized(g_across) * -1.0 : Vec3{0, 0, 1}, setup.drum_radius};
  for (const mesh::TriangleMesh& m : meshes_) {
    std::vector<std::array<int, 3>> tris;
    tris.reserve(m.triangles().size());
    for (const auto& t : m.triangles())
      tris.push_back({static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
    triangles_.push_back(std::move(tris));
  }
}

analysis::ImageSettings RunOutputs::image_settings(const analysis::FlowAnalyzer& flow) const {
  analysis::ImageSettings img;
  img.labels.title = case_name_;
  img.labels.rpm = rpm_;
  img.labels.rotation_sense = rpm_ > 0 ? 1 : (rpm_ < 0 ? -1 : 0);  // positive rpm: positive about the axis (mesh::rotation_rpm)
  (void)flow;
  return img;
}

void RunOutputs::add_series_row(double t, double ke_t, double ke_r, std::int64_t contacts, double torque, double angle_deg) {
  rows_.push_back({t, ke_t, ke_r, contacts, torque, angle_deg});
  if (rows_.size() % 50 == 0) write_series();  // keep the file current for a watching user
}

void RunOutputs::write_series() const {
  std::ostringstream s;
  s << "time_s,kinetic_translational_j,kinetic_rotational_j,contacts,drive_torque_N_m,angle_deg\n";
  for (const SeriesRow& r : rows_)
    s << fmt::format("{:.7g},{:.7g},{:.7g},{},{:.7g},{}\n", r.time, r.ke_translational, r.ke_rotational, r.contacts,
                     r.drive_torque, std::isnan(r.angle_deg) ? std::string() : fmt::format("{:.4f}", r.angle_deg));
  write_file_atomically(dir_ / "series.csv", s.str());
}

void RunOutputs::write_walls(int index, double time) {
  for (std::size_t k = 0; k < meshes_.size(); ++k) {
    const mesh::TriangleMesh& m = meshes_[k];
    std::vector<Vec3> at(m.vertices().size());
    mesh::move_vertices(m.vertices(), mesh::body_to_world(motions_[k], time), at);
    const std::string name = fmt::format("walls_{}_{:05d}.vtp", k, index);
    io::write_mesh_vtp(dir_ / "vtk" / name, io::TriangleMeshView{at, triangles_[k]}, time, vtk_format_);
    pvd_.push_back({time, "vtk/" + name, "walls", static_cast<int>(k) + 1});
  }
}

void RunOutputs::write_vtk_frame(int index, const io::Snapshot& snapshot) {
  std::filesystem::create_directories(dir_ / "vtk");
  const std::string name = fmt::format("particles_{:05d}.vtp", index);
  io::write_snapshot_vtp(dir_ / "vtk" / name, snapshot, vtk_format_);
  pvd_.push_back({snapshot.time, "vtk/" + name, "particles", 0});
  write_walls(index, snapshot.time);  // at their pose of this frame
  write_pvd();
}

// run.pvd holds every dataset (grancal analyze reads it); vtk/particles.pvd and vtk/walls.pvd
// hold one group each, for ParaView (paraview.py), which shows a collection as one dataset.
void RunOutputs::write_pvd() const {
  io::write_pvd(dir_ / "run.pvd", pvd_);
  for (const char* group : {"particles", "walls"}) {
    std::vector<io::PvdEntry> part;
    for (const io::PvdEntry& e : pvd_) {
      if (e.group != group) continue;
      io::PvdEntry local = e;
      local.file = std::filesystem::path(e.file).filename().string();
      local.part = std::string(group) == "walls" ? e.part - 1 : 0;
      part.push_back(local);
    }
    if (!part.empty()) io::write_pvd(dir_ / "vtk" / (std::string(group) + ".pvd"), part);
  }
  if (!paraview_written_) {
    write_paraview_script(dir_, view_);
    paraview_written_ = true;
  }
}

void RunOutputs::write_frame_image(int index, const io::Snapshot& snapshot, const analysis::FlowAnalyzer& flow) const {
  std::filesystem::create_directories(dir_ / "frames");
  const analysis::AngleMeasurement* angle = flow.samples().empty() ? nullptr : &flow.samples().back().angle;
  analysis::write_cross_section_png(dir_ / "frames" / fmt::format("frame_{:05d}.png", index), snapshot, flow.frame(), angle,
                                    image_settings(flow));
}

void RunOutputs::write_angle_series(std::span<const analysis::FlowSample> samples) const {
  analysis::write_flow_series(dir_ / "angle.csv", samples);
}

void RunOutputs::set_motions(std::vector<mesh::MeshMotion> motions) {
  if (motions.size() != meshes_.size()) throw Error("run outputs: one motion per display mesh expected");
  motions_ = std::move(motions);
}

void RunOutputs::write_final_snapshot(const io::Snapshot& snapshot, const analysis::FlowAnalyzer& flow,
                                      std::span<const analysis::FlowSample> series) const {
  write_series();
  write_file_atomically(dir_ / "case.toml", case_toml_);
  if (flow.samples().empty()) return;
  write_angle_series(series);
  // snapshot.png: the last snapshot with the headline angle (not the last frame's); its
  // surface line is the last sample's fit, the one that snapshot shows
  const analysis::FlowSummary summary = flow.summary();
  analysis::ImageSettings img = image_settings(flow);
  img.labels.angle_text = fmt::format("dynamic angle of repose {:.2f} {} {:.2f}{} ({:.3g} to {:.3g} s{}); line: this snapshot",
                                      summary.headline.stats.mean, io::plus_minus_sign, summary.headline.stats.stderr_mean,
                                      io::degree_sign, summary.headline.from_s, summary.headline.to_s,
                                      summary.headline.rule == analysis::WindowRule::insufficient_data ? ", INSUFFICIENT DATA"
                                      : summary.headline.steady                                        ? ", steady"
                                                                                                       : ", NOT steady");
  try {
    analysis::write_cross_section_png(dir_ / "snapshot.png", snapshot, flow.frame(), &flow.samples().back().angle, img);
    std::vector<double> t, a;
    for (const analysis::FlowSample& s : series) {
      t.push_back(s.time);
      a.push_back(s.angle.angle_deg);
    }
    analysis::AnglePlotSettings plot;
    plot.title = case_name_;
    analysis::write_angle_plot_png(dir_ / "angle.png", t, a, summary.headline, plot);
  } catch (const Error& e) {
    log::warn("snapshot.png / angle.png not written: {}", e.what());
  }
}

std::filesystem::path RunOutputs::write_summary(const nlohmann::json& summary) const {
  const auto path = dir_ / "summary.json";
  write_file_atomically(path, summary.dump(2) + "\n");
  return path;
}

double RunOutputs::mean_torque(double from_time, double to_time) const {
  double sum = 0.0;
  int n = 0;
  for (const SeriesRow& r : rows_)
    if (r.time >= from_time && r.time <= to_time) { sum += r.drive_torque; ++n; }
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
