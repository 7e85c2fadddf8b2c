#pragma once
// A job is one child process of the grancal binary: the fill-and-settle of a parameter set
// (`--settle-only`, its bed shared by that set's speeds), one drum run at one speed, or, with
// [experiment] speed_ladder, one run through all of a set's speeds (rotation.step_up_rpm,
// drum/speed_ladder.hpp) that gives one record per speed. Jobs are plain data so that the MPI
// coordinator can send them to workers.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "grancal/campaign/campaign_spec.hpp"

namespace grancal::campaign {

enum class JobKind { settle, run, ladder };

struct Job {
  JobKind kind = JobKind::run;
  int run = 0;                        // run number (0 for a settle job; a ladder's first run)
  int point = 0;                      // parameter set number
  double rpm = 0.0;                   // (a ladder: its first stage's)
  // a ladder: its stages' speeds (ascending), and the runs it gives with the stage of each
  std::vector<double> ladder_rpm;
  std::vector<int> ladder_runs, ladder_stage;
  std::vector<double> params;
  bool from_bed = false;              // starts from the point's settled bed
  std::filesystem::path dir;          // where the child writes (RUNDIR)
  std::vector<std::string> args;      // the child's arguments, without --out and --threads
  // The child's arguments to continue the run from RUNDIR/checkpoint.bin, left by a child
  // that was killed (without --threads); empty where it cannot: a fill, a stand-in run.
  std::vector<std::string> resume_args;

  std::string label() const;          // "run 17", "fill of set 4" or "ladder of set 4 (runs 16-20)"
  int runs() const;                   // the runs it gives: 0 (a fill), 1, or a ladder's
};

struct JobOutcome {
  bool ok = false;
  std::string message;                // why it failed
  double wall_s = 0.0;                // as measured by whoever ran the child
  nlohmann::json summary;             // RUNDIR/summary.json of a successful run
};

// The wall time the job's result cost: the child's own summary's (for a run continued from
// its checkpoint, every try's up to its checkpoint), else the time its last child ran.
double wall_cost_s(const JobOutcome& outcome);

nlohmann::json to_json(const Job& job);
Job job_from_json(const nlohmann::json& j);
nlohmann::json to_json(const JobOutcome& outcome);
JobOutcome outcome_from_json(const nlohmann::json& j);

// Folder layout under the campaign's --out DIR.
std::filesystem::path run_dir(const std::filesystem::path& out, int run);
std::filesystem::path bed_dir(const std::filesystem::path& out, int point);
std::filesystem::path bed_file(const std::filesystem::path& out, int point);  // bed_dir/settled_bed.bin

// Where a run's child writes its checkpoint (grancal run's RUNDIR/checkpoint.bin).
std::filesystem::path checkpoint_file(const Job& job);

// The child's arguments for a job of this campaign (without --out and --threads).
std::vector<std::string> job_arguments(const CampaignSpec& spec, const Job& job, const std::filesystem::path& out);
// The arguments that continue it from its checkpoint (Job::resume_args): a drum run's or
// ladder's arguments without --from-bed (the checkpoint holds the bed) and with --resume
// RUNDIR; the child refuses a checkpoint of another case or other --set values (exit 2).
std::vector<std::string> resume_arguments(const CampaignSpec& spec, const Job& job);

// How a job's child is started: its threads, and the wall seconds between a run's checkpoints
// (`grancal run --checkpoint-every`; 0: none, and a killed run starts again from nothing).
struct ChildSettings {
  int threads = 1;
  double checkpoint_every_s = 300.0;
};

// Full argument list given to the child: args + --out + --threads (+ --checkpoint-every for a
// run), or with `resume` its resume_args + --threads (+ --checkpoint-every).
std::vector<std::string> child_arguments(const Job& job, const ChildSettings& child, bool resume = false);
// The folder the child writes to: the run folder, or for a fill "<bed_dir>.partial",
// renamed to bed_dir only once the fill succeeded (a killed fill leaves no bed).
std::filesystem::path working_dir(const Job& job);

// Prepares the folder before the child starts. A run whose folder holds the checkpoint of a
// child that was killed (the campaign's process with it: a session's end, kill -9) and the
// record of the same arguments (RUNDIR/job.json, written here when the run starts: its
// arguments and the grancal version) is continued: the folder is kept and this returns true,
// and the child is started with resume_args. Otherwise what an earlier try left is removed,
// the record written, and this returns false. A continued run that fails (its checkpoint
// refused: damaged, of another grancal or another case; or anything else) is started once more
// from nothing by the executors before a failure is recorded.
bool prepare_job(const Job& job);
// Deletes the run's checkpoint: its next start is from nothing.
void discard_checkpoint(const Job& job);
// What a failed child said: the last line of its run.log that holds "error:", else its last
// line ("" if none).
std::string last_error_line(const Job& job);
// Turns the child's exit status into an outcome: reads summary.json of a run, moves a
// finished bed into place. exit_status is the exit code, or 128 + signal number. A run
// that failed loses its checkpoint, so that a retry (--retry-failed) starts it afresh.
JobOutcome finish_job(const Job& job, int exit_status, double wall_s);

// A fill records what it filled in bed_dir/fill.json (point, parameter values and the child's
// arguments: the case and every --set), written before the folder is moved into place, so a bed
// and its record appear together. A bed is reused only for the same arguments; this says why
// not ("" if it may be reused): no record (an older grancal's bed), or other arguments (the
// set's number now belongs to other parameters, or the case changed).
std::string bed_mismatch(const Job& settle_job);

// Parses the angle statistics etc. of summary.json into a record (run, point, rpm, params
// are taken from the job). Throws grancal::Error when a required field is missing.
struct RunRecord;
RunRecord record_from_outcome(const Job& job, const JobOutcome& outcome);
// A ladder's records, one per ladder_runs entry, each from its stage in summary.json's
// "stages" (the top level gives particles, times, version); all failed when the job failed
// or its summary lacks a stage.
std::vector<RunRecord> records_from_ladder(const Job& job, const JobOutcome& outcome);

}  // namespace grancal::campaign
