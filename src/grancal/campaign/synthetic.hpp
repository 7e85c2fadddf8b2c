#pragma once
// The synthetic experiment behind the hidden `grancal synthetic-run` subcommand: a stand-in
// for `grancal run` whose angle is a formula of the parameters and the speed plus seeded
// noise, taking a set wall time, and writing the same RUNDIR/summary.json (or, with
// settle_only, RUNDIR/settled_bed.bin). Used to test campaigns without the DEM engine.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace grancal::campaign {

struct SyntheticRun {
  std::string angle_formula;
  std::map<std::string, double> variables;  // parameter name -> value ("rpm" is added)
  std::string fail_when;                    // formula; the run fails when it is > 0
  std::string slipping_when;                // formula; regime "slipping" when it is > 0, else "rolling"
  // the drum speed and the noise seed; several: a speed ladder, one stage each (summary.json's
  // "stages", the top level the last stage's, as `grancal run` writes them)
  std::vector<double> rpm;
  std::vector<std::uint64_t> seed;
  double noise_deg = 0.0;
  double duration_s = 0.0;
  bool settle_only = false;
  std::optional<std::filesystem::path> from_bed;  // must exist
  std::filesystem::path out;
};

// Sleeps duration_s, then writes the outputs atomically. Throws grancal::Error when
// fail_when > 0 (at any of the speeds), from_bed is missing, or rpm and seed differ in length.
void run_synthetic(const SyntheticRun& run);

}  // namespace grancal::campaign
