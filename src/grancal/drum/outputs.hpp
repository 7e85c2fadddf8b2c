#pragma once
// The run folder: summary.json, series.csv, angle.csv (every measured snapshot,
// flow_output.hpp) and angle.png (angle_plot.hpp), case.toml, run.pvd with vtk/
// (particles_NNNNN.vtp and, per wall mesh K, walls_K_NNNNN.vtp at the walls' pose of that
// frame; binary or ASCII per output.vtk_format; vtk/particles.pvd and vtk/walls.pvd with
// paraview.py for ParaView), snapshot.png and frames/ images. Every file is written to a
// temporary name and renamed, so a crash never leaves a half-written file.
#include <filesystem>
#include <limits>
#include <span>
#include <nlohmann/json.hpp>
#include <vector>

#include "grancal/analysis/flow_analyzer.hpp"
#include "grancal/analysis/image.hpp"
#include "grancal/core/binary_io.hpp"
#include "grancal/drum/paraview_script.hpp"
#include "grancal/drum/setup.hpp"
#include "grancal/io/snapshot.hpp"
#include "grancal/io/vtk.hpp"

namespace grancal::drum {

struct SeriesRow {
  double time, ke_translational, ke_rotational;
  std::int64_t contacts;
  double drive_torque, angle_deg;
};

class RunOutputs {
 public:
  RunOutputs(std::filesystem::path dir, const DrumSetup& setup);

  void add_series_row(double t, double ke_t, double ke_r, std::int64_t contacts, double torque, double angle_deg);
  void write_vtk_frame(int index, const io::Snapshot& snapshot);
  void write_frame_image(int index, const io::Snapshot& snapshot, const analysis::FlowAnalyzer& flow) const;
  void write_angle_series(std::span<const analysis::FlowSample> samples) const;
  // series.csv, angle.csv (`series`: every sample of the run, all stages of a speed ladder),
  // case.toml, snapshot.png (with `flow`'s headline: the last stage's) and angle.png at the
  // end of a run (output.images adds frames/ at every VTK frame).
  void write_final_snapshot(const io::Snapshot& snapshot, const analysis::FlowAnalyzer& flow,
                            std::span<const analysis::FlowSample> series) const;
  std::filesystem::path write_summary(const nlohmann::json& summary) const;
  // over the series rows from from_time to to_time
  double mean_torque(double from_time, double to_time = std::numeric_limits<double>::infinity()) const;
  // The display meshes' motions from now on (a speed ladder's stage, drum/speed_ladder.hpp).
  void set_motions(std::vector<mesh::MeshMotion> motions);

  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  void write_series() const;
  void write_walls(int index, double time);
  void write_pvd() const;

  analysis::ImageSettings image_settings(const analysis::FlowAnalyzer& flow) const;

  std::filesystem::path dir_;
  std::string case_toml_;
  std::string case_name_;
  double rpm_ = 0;
  io::VtkFormat vtk_format_;
  std::vector<mesh::TriangleMesh> meshes_;
  std::vector<mesh::MeshMotion> motions_;
  std::vector<std::vector<std::array<int, 3>>> triangles_;
  ParaviewView view_;
  mutable bool paraview_written_ = false;
  std::vector<SeriesRow> rows_;
  std::vector<io::PvdEntry> pvd_;
};

}  // namespace grancal::drum
