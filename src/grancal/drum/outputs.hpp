#pragma once
// The run folder: summary.json, series.csv, case.toml, vtk/ (particles_NNNNN.vtp, walls.vtp,
// run.pvd), snapshot.png and frames/ images. Every file is written to a temporary name and
// renamed, so a crash never leaves a half-written file.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "grancal/analysis/flow_analyzer.hpp"
#include "grancal/core/binary_io.hpp"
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
  void write_walls(const DrumSetup& setup);
  void write_vtk_frame(int index, const io::Snapshot& snapshot);
  void write_frame_image(int index, const io::Snapshot& snapshot, const analysis::FlowAnalyzer& flow) const;
  // series.csv, case.toml and snapshot.png at the end of a run.
  void write_final_snapshot(const io::Snapshot& snapshot, const analysis::FlowAnalyzer& flow) const;
  std::filesystem::path write_summary(const nlohmann::json& summary) const;
  double mean_torque(double from_time) const;  // over the series rows from from_time on

  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  void write_series() const;
  void write_pvd() const;

  std::filesystem::path dir_;
  std::string case_toml_;
  std::vector<SeriesRow> rows_;
  std::vector<io::PvdEntry> pvd_;
};

}  // namespace grancal::drum
