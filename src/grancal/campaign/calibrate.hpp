#pragma once
// `grancal calibrate CAMPAIGN --out DIR`: checks the campaign (before any run), opens or
// continues the results store, executes the runs locally or under MPI, then writes the
// answer (calibration.json, runs.csv) and prints its table.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>

#include "grancal/campaign/campaign_spec.hpp"
#include "grancal/campaign/driver.hpp"

namespace grancal::campaign {

struct CalibrateOptions {
  std::filesystem::path campaign;
  std::filesystem::path out;        // empty: "<campaign file stem>-calibration" in the working folder
  bool resume = false;              // continue DIR/campaign.sqlite
  bool retry_failed = false;        // with resume: run failed runs again
  int jobs = 0;                     // runs at once on one machine (0 = fill the cores)
  int threads_per_run = 0;          // 0 = the campaign's setting, else chosen to fill the cores
  double checkpoint_every_s = 300.0;  // wall seconds between a run's checkpoints (0: none)
  bool analyse = true;              // write the answer at the end
  bool check_only = false;          // read and check the campaign (and the base case), run nothing
  bool answer_so_far = false;       // answer from the runs DIR's store holds now (read-only), run nothing
  bool json = false;                // with answer_so_far: print the calibration.json document instead of the table
  std::filesystem::path executable; // empty: this binary (/proc/self/exe)
  // Called on the coordinator after every recorded run and once at the end (complete = true,
  // after the answer is written); `grancal calibrate` rewrites the campaign's report page.
  std::function<void(const CampaignSpec& spec, const std::filesystem::path& out, const Progress& progress, bool complete)>
      on_progress;
};

// Returns the process exit code (0 = every run succeeded; 1 = finished, some runs failed).
// Throws grancal::Error / InputError on bad input, before any run and leaving an existing
// database untouched.
int calibrate(const CalibrateOptions& options);

// `--answer-so-far`: the calibration.json document of the runs OUT's store holds now, plus a
// "so_far" object (store, runs_ok, sets, sets_without_runs). It opens the store read-only, so
// it may be asked while the campaign runs in another process (SQLite readers do not block its
// writer), and it writes nothing; a set in flight enters with the speeds it has finished.
// Throws grancal::Error if the store is missing or belongs to another campaign definition.
nlohmann::json answer_so_far_document(const CampaignSpec& spec, const std::filesystem::path& out);

}  // namespace grancal::campaign
