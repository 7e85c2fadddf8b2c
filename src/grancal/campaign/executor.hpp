#pragma once
// Executing a campaign's jobs: on one machine as several child processes at once, or on a
// cluster with MPI (rank 0 coordinates and owns the store, every other rank runs one job at
// a time and sends back its outcome). Both drive the same CampaignDriver.
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>

#include "grancal/campaign/driver.hpp"

namespace grancal::campaign {

// How many runs at once and how many threads each, to fill the cores: a thread count given
// fixes the number of runs (cores / threads) and the other way round; with neither, one
// thread per run while there are more jobs than cores, else the cores shared among them.
struct SlotPlan {
  int runs_at_once = 1;
  int threads_per_run = 1;
};
SlotPlan plan_slots(int cores, int jobs_wanted, int threads_wanted, int jobs_left);

// Prints overall progress (done, running, failed, ETA), at most every interval. The ETA is
// the wall time per run finished in this session (fills included, a speed ladder's runs
// counted each; a run continued from its checkpoint with all its tries, wall_cost_s) times the
// runs left, over the jobs that run at once.
class ProgressReporter {
 public:
  explicit ProgressReporter(int parallel, double interval_s = 2.0);
  void job_finished(const Job& job, double wall_s);
  void report(const Progress& p, int runs_left, bool force = false);
  std::optional<double> eta_s(int runs_left) const;  // none before the first run finished

 private:
  int parallel_;
  double interval_s_;
  double wall_sum_ = 0.0;
  int runs_finished_ = 0;
  std::chrono::steady_clock::time_point last_ = {};
};

struct LocalOptions {
  std::filesystem::path exe;  // binary the jobs are started from
  SlotPlan slots;
  double checkpoint_every_s = 300.0;  // a run's checkpoints (ChildSettings)
  std::string resume_command;         // printed after Ctrl-C or SIGTERM
};

// Runs every job as a child process, slots.runs_at_once at a time, until the driver is
// complete. Ctrl-C or SIGTERM stops it: the runs in flight are sent SIGINT, write their
// checkpoints and stop, and it throws grancal::Error with the resume command (a second signal
// ends the process at once).
void run_local(CampaignDriver& driver, const LocalOptions& options);

}  // namespace grancal::campaign
