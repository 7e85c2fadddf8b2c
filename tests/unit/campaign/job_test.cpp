#include "grancal/campaign/job.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>

#include "test_util.hpp"

namespace grancal::campaign {
namespace {

using test::ScratchDir;

Job settle_job(const std::filesystem::path& out, int point, std::vector<double> params) {
  Job job;
  job.kind = JobKind::settle;
  job.point = point;
  job.params = std::move(params);
  job.dir = bed_dir(out, point);
  job.args = {"run", "case.toml", "--set", fmt::format("mu={}", job.params[0]), "--settle-only"};
  return job;
}

// What a fill child leaves: a settled bed in the working folder, then exit status 0.
void fill(const Job& job) {
  prepare_job(job);
  std::ofstream(working_dir(job) / "settled_bed.bin") << "bed";
  ASSERT_TRUE(finish_job(job, 0, 1.0).ok);
}

// A bed is reused only by the fill that made it: the same set's arguments. The set's number
// given to other parameters (a resumed sequential design) or a bed without its record (an older
// grancal's) is refused, with the reason.
TEST(BedRecord, ABedIsReusedOnlyForTheArgumentsThatFilledIt) {
  ScratchDir dir("bed-record");
  const Job first = settle_job(dir.path(), 2, {0.25});
  fill(first);
  EXPECT_TRUE(std::filesystem::exists(bed_file(dir.path(), 2)));
  EXPECT_FALSE(std::filesystem::exists(working_dir(first))) << "the fill's folder is moved into place";
  EXPECT_EQ(bed_mismatch(first), "");

  const Job other = settle_job(dir.path(), 2, {0.75});
  const std::string why = bed_mismatch(other);
  EXPECT_NE(why.find("other settings"), std::string::npos) << why;
  EXPECT_NE(why.find("mu=0.25"), std::string::npos) << why;
  EXPECT_NE(why.find("mu=0.75"), std::string::npos) << why;

  std::filesystem::remove(bed_dir(dir.path(), 2) / "fill.json");
  EXPECT_NE(bed_mismatch(first).find("older grancal"), std::string::npos);

  std::ofstream(bed_dir(dir.path(), 2) / "fill.json") << "{\"args\": [";
  EXPECT_NE(bed_mismatch(first).find("unreadable"), std::string::npos);
}

Job run_job(const std::filesystem::path& out, int run, double mu) {
  Job job;
  job.kind = JobKind::run;
  job.run = run;
  job.point = 1;
  job.rpm = 30.0;
  job.params = {mu};
  job.dir = run_dir(out, run);
  job.args = {"run", "case.toml", "--set", fmt::format("mu={}", mu), "--set", "rotation.speed_rpm=30"};
  job.resume_args = {"run", "--resume", job.dir.string(), "--early-stop-stderr", "0.1"};
  return job;
}

// A run killed with the campaign (a session's end) leaves its last periodic checkpoint; the
// resumed campaign continues it, but only for the job that started it (RUNDIR/job.json), and
// a failed run loses its checkpoint, so that a retry starts afresh.
TEST(RunFolder, AKilledRunContinuesFromItsCheckpointOnlyForTheSameJob) {
  ScratchDir dir("run-folder");
  const Job job = run_job(dir.path(), 7, 0.25);
  ASSERT_FALSE(prepare_job(job)) << "a new run starts from nothing";
  ASSERT_TRUE(std::filesystem::exists(job.dir / "job.json"));
  EXPECT_EQ(child_arguments(job, {2, 60.0}),
            (std::vector<std::string>{"run", "case.toml", "--set", "mu=0.25", "--set", "rotation.speed_rpm=30", "--out",
                                      job.dir.string(), "--threads", "2", "--checkpoint-every", "60"}));
  // killed before its first checkpoint: nothing to continue
  std::ofstream(job.dir / "run.log") << "first try\n";
  EXPECT_FALSE(prepare_job(job));
  EXPECT_FALSE(std::filesystem::exists(job.dir / "run.log")) << "the folder is cleared for a fresh start";

  // killed after a checkpoint: the folder is kept and the child resumes
  std::ofstream(job.dir / "checkpoint.bin") << "state";
  std::ofstream(job.dir / "run.log") << "first try\n";
  EXPECT_TRUE(prepare_job(job));
  EXPECT_TRUE(std::filesystem::exists(job.dir / "run.log"));
  EXPECT_TRUE(std::filesystem::exists(job.dir / "checkpoint.bin"));
  EXPECT_EQ(child_arguments(job, {1, 300.0}, true),
            (std::vector<std::string>{"run", "--resume", job.dir.string(), "--early-stop-stderr", "0.1", "--threads", "1",
                                      "--checkpoint-every", "300"}));

  // the same run number for another job (other parameters, another case): started afresh
  const Job other = run_job(dir.path(), 7, 0.75);
  EXPECT_FALSE(prepare_job(other));
  EXPECT_FALSE(std::filesystem::exists(other.dir / "checkpoint.bin"));

  // a checkpoint without the record (an older grancal's run), or with a damaged one
  std::ofstream(job.dir / "checkpoint.bin") << "state";
  std::filesystem::remove(job.dir / "job.json");
  EXPECT_FALSE(prepare_job(job));
  std::ofstream(job.dir / "checkpoint.bin") << "state";
  std::ofstream(job.dir / "job.json") << "{\"args\": [";
  EXPECT_FALSE(prepare_job(job));

  // a run that fails loses its checkpoint
  std::ofstream(job.dir / "checkpoint.bin") << "state";
  ASSERT_TRUE(prepare_job(job));
  const JobOutcome failed = finish_job(job, 128 + 9, 1.0);
  EXPECT_FALSE(failed.ok);
  EXPECT_NE(failed.message.find("killed by signal 9"), std::string::npos) << failed.message;
  EXPECT_FALSE(std::filesystem::exists(job.dir / "checkpoint.bin"));
  EXPECT_FALSE(prepare_job(job));

  // what cannot resume (a fill; a stand-in run, with no resume_args) writes no record and never resumes
  Job stand_in = run_job(dir.path(), 8, 0.5);
  stand_in.resume_args.clear();
  EXPECT_FALSE(prepare_job(stand_in));
  EXPECT_FALSE(std::filesystem::exists(stand_in.dir / "job.json"));
  std::ofstream(stand_in.dir / "checkpoint.bin") << "state";
  EXPECT_FALSE(prepare_job(stand_in));
  EXPECT_EQ(child_arguments(stand_in, {1, 300.0}).back(), "1") << "no --checkpoint-every for a child that takes none";
}

// A continued run's cost is its summary's wall time (every try up to its checkpoint), not only
// the last child's; without a summary (a failed job) it is the time the child ran.
TEST(RunFolder, AContinuedRunCostsTheWallTimeOfAllItsTries) {
  JobOutcome o;
  o.wall_s = 120.0;
  EXPECT_EQ(wall_cost_s(o), 120.0);
  o.summary = {{"wall_s", 1500.0}};
  EXPECT_EQ(wall_cost_s(o), 1500.0);
  o.summary = {{"angle_deg", 40.0}};
  EXPECT_EQ(wall_cost_s(o), 120.0);
}

// A drum run continues with the arguments it was started with (so the child checks its
// checkpoint against that case and those --set values), less the bed, which the checkpoint
// holds; a fill and a stand-in run do not continue.
TEST(RunFolder, ARunContinuesWithItsOwnCaseAndSettingsLessTheBed) {
  CampaignSpec spec;
  spec.experiment.kind = ExperimentKind::drum;
  Job job = run_job("/tmp/out", 3, 0.5);
  job.args = {"run", "case.toml", "--set", "mu=0.5", "--from-bed", "/tmp/out/beds/set_001/settled_bed.bin",
              "--early-stop-stderr", "0.3"};
  EXPECT_EQ(resume_arguments(spec, job), (std::vector<std::string>{"run", "case.toml", "--set", "mu=0.5", "--early-stop-stderr",
                                                                   "0.3", "--resume", job.dir.string()}));
  Job fill = job;
  fill.kind = JobKind::settle;
  EXPECT_TRUE(resume_arguments(spec, fill).empty());
  spec.experiment.kind = ExperimentKind::synthetic;
  EXPECT_TRUE(resume_arguments(spec, job).empty());
}

// The MPI coordinator sends jobs as JSON: the resume arguments travel with them.
TEST(RunFolder, AJobKeepsItsResumeArgumentsThroughJson) {
  const Job job = run_job("/tmp/out", 3, 0.5);
  const Job back = job_from_json(to_json(job));
  EXPECT_EQ(back.args, job.args);
  EXPECT_EQ(back.resume_args, job.resume_args);
}

}  // namespace
}  // namespace grancal::campaign
