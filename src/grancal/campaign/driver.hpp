#pragma once
// The campaign's bookkeeping, independent of how jobs are executed (local child processes
// or MPI workers): which jobs are ready, what a finished job means, what is left. Only the
// process that owns the driver (the coordinator) writes the results store.
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "grancal/campaign/campaign_spec.hpp"
#include "grancal/campaign/job.hpp"
#include "grancal/campaign/point_source.hpp"
#include "grancal/campaign/store.hpp"

namespace grancal::campaign {

struct Progress {
  int total = 0;      // runs the campaign makes (a search: at most)
  int done = 0;       // finished ok, this session or before
  int failed = 0;
  int running = 0;    // jobs in flight (fills included)
  int skipped = 0;    // found finished in the store on --resume
  bool search = false;  // a surrogate or sequential design: total is its budget, it may stop earlier
};

class CampaignDriver {
 public:
  // Reads the store's finished runs (runs not to repeat); retry_failed reruns failed ones.
  CampaignDriver(const CampaignSpec& spec, Store& store, std::filesystem::path out, bool retry_failed);

  // A job that can start now, or nullopt (nothing ready: wait for a job to finish).
  std::optional<Job> next_job();
  // Records a finished job: a run goes to the store in one transaction.
  void finish(const Job& job, const JobOutcome& outcome);
  // True when every job has finished and no more will come.
  bool complete() const;
  Progress progress() const { return progress_; }
  // Runs still to start (for the ETA), counting a fill as a job.
  int jobs_left() const;
  // How many jobs the executor runs at once (passed to the design).
  void set_parallel(int runs_at_once) { source_->set_parallel(runs_at_once); }
  // Called after each run is recorded in the store (e.g. to rewrite the progress page).
  void on_recorded(std::function<void()> callback) { on_recorded_ = std::move(callback); }

 private:
  struct SetState {
    ParameterSet set;
    std::vector<std::optional<RunRecord>> records;  // per condition
    bool bed_ready = false;
    bool evaluated = false;
  };

  int run_number(int point, std::size_t condition) const;
  bool pull_set();
  void schedule(SetState& state);
  Job make_job(JobKind kind, const SetState& state, std::size_t condition, bool from_bed) const;
  // One run through the missing conditions' speeds (rpms: ascending, distinct).
  Job make_ladder_job(const SetState& state, const std::vector<std::size_t>& missing, const std::vector<double>& rpms) const;
  void record_run(SetState& state, std::size_t condition, RunRecord record);
  void check_evaluated(SetState& state);
  // Screening (design.screen_deg): the condition a set runs first; nullopt without screening.
  std::optional<std::size_t> screening_condition() const;
  // Its screening run is stored and missed the measured angle by more than screen_deg: the set
  // is complete with that run alone (a failed run does not screen a set out).
  bool screened_out(const SetState& state) const;
  bool set_complete(const SetState& state) const;  // every speed stored, or screened out
  void restore_from_store(bool retry_failed);

  const CampaignSpec& spec_;
  Store& store_;
  std::filesystem::path out_;
  std::unique_ptr<PointSource> source_;
  std::map<int, SetState> sets_;
  std::deque<Job> ready_;
  std::deque<int> resumed_sets_;         // incomplete stored sets a search wants completed
  std::map<int, RunRecord> stored_;      // finished runs found in the store
  int in_flight_ = 0;
  int beds_saved_ = 0;
  int not_run_ = 0;                      // runs of screened-out sets found on resume (not in the total)
  Progress progress_;
  std::function<void()> on_recorded_;
};

}  // namespace grancal::campaign
