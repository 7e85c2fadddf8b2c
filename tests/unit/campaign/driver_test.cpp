#include "grancal/campaign/driver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "grancal/campaign/executor.hpp"
#include "grancal/core/error.hpp"
#include "test_util.hpp"

namespace grancal::campaign {
namespace {

using test::ScratchDir;
using test::synthetic_campaign;

// The outcome a drum run would report: the synthetic formula 20 + 15 static + 5 rolling + 0.1 rpm.
JobOutcome fake_outcome(const Job& job) {
  JobOutcome o;
  o.ok = true;
  o.wall_s = 0.01;
  if (job.kind == JobKind::settle) return o;
  auto measurement = [&](double rpm) {
    const double angle = 20 + 15 * job.params[1] + 5 * job.params[0] + 0.1 * rpm;
    return nlohmann::json{
        {"angle_deg", {{"mean", angle}, {"std", 0.1}, {"stderr", 0.02}, {"upper", angle}, {"lower", angle}, {"samples", 25}}},
        {"regime", "rolling"}, {"rpm", rpm}};
  };
  o.summary = measurement(job.kind == JobKind::ladder ? job.ladder_rpm.back() : job.rpm);
  o.summary.update({{"particles", 100}, {"lost_particles", 0}, {"simulated_s", 3.0}});
  if (job.kind == JobKind::ladder) {
    o.summary["stages"] = nlohmann::json::array();
    for (std::size_t k = 0; k < job.ladder_rpm.size(); ++k) {
      nlohmann::json st = measurement(job.ladder_rpm[k]);
      const double t0 = static_cast<double>(k);
      st.update({{"start_s", t0}, {"end_s", t0 + 1.0}});
      o.summary["stages"].push_back(st);
    }
  }
  return o;
}

struct DriveLog {
  std::vector<Job> started;
  int settles = 0;
};

// Executes every job in process, `parallel` at a time, finishing them oldest first; stops
// after max_runs finished runs (a "kill") when max_runs >= 0.
DriveLog drive(CampaignDriver& d, std::size_t parallel, int max_runs = -1) {
  DriveLog log;
  std::vector<Job> running;
  int runs = 0;
  while (!d.complete()) {
    while (running.size() < parallel) {
      std::optional<Job> j = d.next_job();
      if (!j) break;
      log.started.push_back(*j);
      running.push_back(*j);
    }
    if (running.empty()) ADD_FAILURE() << "stalled";
    if (running.empty()) break;
    const Job j = running.front();
    running.erase(running.begin());
    if (j.kind == JobKind::settle) ++log.settles;
    d.finish(j, fake_outcome(j));
    if (j.kind != JobKind::settle && ++runs == max_runs) break;
  }
  return log;
}

TEST(CampaignDriver, FillsEachSetOnceAndStartsItsSpeedsFromTheBed) {
  ScratchDir dir("driver-beds");
  const CampaignSpec spec = load_campaign(dir.write("c.toml", synthetic_campaign()));
  Store store = Store::create(dir.path() / "c.sqlite", spec.name, definition_hash(spec), spec.parameter_names());
  CampaignDriver d(spec, store, dir.path(), false);
  const DriveLog log = drive(d, 4);
  EXPECT_TRUE(d.complete());
  EXPECT_EQ(log.settles, 25);  // one fill per parameter set ...
  std::set<int> filled, runs;
  for (const Job& j : log.started) {
    if (j.kind == JobKind::settle) {
      filled.insert(j.point);
      continue;
    }
    EXPECT_TRUE(filled.count(j.point)) << "run " << j.run << " started before its set's fill";
    EXPECT_TRUE(j.from_bed);
    EXPECT_EQ(j.run, (j.point - 1) * 2 + (j.rpm == 10 ? 1 : 2));  // run = (set - 1) * speeds + speed index
    EXPECT_TRUE(runs.insert(j.run).second) << "run " << j.run << " started twice";
  }
  EXPECT_EQ(runs.size(), 50u);  // ... shared by its 2 speeds
  EXPECT_EQ(store.runs().size(), 50u);
  EXPECT_EQ(d.progress().done, 50);
  EXPECT_EQ(d.progress().failed, 0);
}

TEST(CampaignDriver, ASpeedLadderRunsEachSetOnceThroughItsSpeedsAndRecordsEachSpeed) {
  ScratchDir dir("driver-ladder");
  std::string text = synthetic_campaign();
  text.replace(text.find("kind = \"synthetic\""), 18, "kind = \"synthetic\"\nspeed_ladder = true");
  // conditions out of speed order: the ladder still climbs, and each run keeps its condition's number
  text.replace(text.find("rpm = 10"), 8, "rpm = 40");
  const CampaignSpec spec = load_campaign(dir.write("c.toml", text));
  ASSERT_TRUE(spec.experiment.speed_ladder);
  Store store = Store::create(dir.path() / "c.sqlite", spec.name, definition_hash(spec), spec.parameter_names());
  CampaignDriver d(spec, store, dir.path(), false);
  const DriveLog log = drive(d, 2);
  EXPECT_TRUE(d.complete());
  EXPECT_EQ(log.settles, 25);
  int ladders = 0;
  for (const Job& j : log.started) {
    if (j.kind == JobKind::settle) continue;
    ASSERT_EQ(j.kind, JobKind::ladder);
    ++ladders;
    EXPECT_EQ(j.ladder_rpm, (std::vector<double>{20.0, 40.0}));
    EXPECT_EQ(j.ladder_runs, (std::vector<int>{(j.point - 1) * 2 + 1, (j.point - 1) * 2 + 2}));
    EXPECT_EQ(j.ladder_stage, (std::vector<int>{1, 0}));  // condition 1 (40 rpm) is the second stage
    EXPECT_EQ(j.run, (j.point - 1) * 2 + 2);              // the folder: the run at the lowest speed
    EXPECT_DOUBLE_EQ(j.rpm, 20.0);
    EXPECT_TRUE(j.from_bed);
    const Job back = job_from_json(to_json(j));  // what the MPI coordinator sends
    EXPECT_EQ(back.ladder_rpm, j.ladder_rpm);
    EXPECT_EQ(back.ladder_runs, j.ladder_runs);
    EXPECT_EQ(back.ladder_stage, j.ladder_stage);
    EXPECT_EQ(back.kind, JobKind::ladder);
  }
  EXPECT_EQ(ladders, 25);
  const std::vector<RunRecord> all = store.runs();
  ASSERT_EQ(all.size(), 50u);
  for (const RunRecord& r : all) {
    EXPECT_EQ(r.status, "ok") << r.message;
    EXPECT_DOUBLE_EQ(r.rpm, r.run % 2 == 1 ? 40.0 : 20.0);
    EXPECT_DOUBLE_EQ(r.angle.mean, 20 + 15 * r.params[1] + 5 * r.params[0] + 0.1 * r.rpm);  // its own stage's angle
    EXPECT_DOUBLE_EQ(r.simulated_s, 1.0);
  }
  // a ladder whose summary lacks a stage fails both its runs, with the reason
  Job j = log.started.back();
  JobOutcome o = fake_outcome(j);
  o.summary["stages"].erase(1);
  const std::vector<RunRecord> bad = records_from_ladder(j, o);
  ASSERT_EQ(bad.size(), 2u);
  const int broken = bad[0].status == "failed" ? 0 : 1;
  EXPECT_EQ(bad[static_cast<std::size_t>(broken)].status, "failed");
  EXPECT_NE(bad[static_cast<std::size_t>(broken)].message.find("bad summary.json"), std::string::npos);
  EXPECT_EQ(bad[static_cast<std::size_t>(1 - broken)].status, "ok");
}

TEST(CampaignDriver, ResumeRunsOnlyWhatIsMissing) {
  ScratchDir dir("driver-resume");
  const CampaignSpec spec = load_campaign(dir.write("c.toml", synthetic_campaign()));
  std::set<int> first;
  {
    Store store = Store::create(dir.path() / "c.sqlite", spec.name, definition_hash(spec), spec.parameter_names());
    CampaignDriver d(spec, store, dir.path(), false);
    drive(d, 3, 17);  // "killed" after 17 finished runs, others in flight are lost
    for (const RunRecord& r : store.runs()) first.insert(r.run);
  }
  ASSERT_EQ(first.size(), 17u);
  Store store = Store::open_for_resume(dir.path() / "c.sqlite", definition_hash(spec));
  CampaignDriver d(spec, store, dir.path(), false);
  EXPECT_EQ(d.progress().skipped, 17);
  const DriveLog log = drive(d, 3);
  for (const Job& j : log.started) {
    if (j.kind == JobKind::run) {
      EXPECT_FALSE(first.count(j.run)) << "run " << j.run << " finished before and was run again";
    }
  }
  const std::vector<RunRecord> all = store.runs();
  ASSERT_EQ(all.size(), 50u);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i].run, static_cast<int>(i) + 1);  // no loss, no duplicate
}

// Screening (design.screen_deg): a set runs its screening speed (the median, 20 rpm) first and
// its other speeds only if the angle there lies within 3 deg of the measured one; a resume
// neither reruns a screened-out set nor forgets one that passed.
const char* screening_campaign = R"(
[campaign]
name = "screen"
seed = 3
[experiment]
kind = "synthetic"
[experiment.synthetic]
angle = "20 + 15*static + 5*rolling + 0.1*rpm"
[[parameter]]
name = "rolling"
key = "materials.pair.particle.particle.mu_r"
bounds = [0.0, 1.0]
[[parameter]]
name = "static"
key = "materials.pair.particle.particle.mu"
bounds = [0.0, 1.0]
[design]
kind = "sequential"
initial_points = 6
budget = 10
screen_deg = 3.0
[[condition]]
rpm = 10
angle_deg = 31.0
uncertainty_deg = 0.5
[[condition]]
rpm = 30
angle_deg = 33.0
uncertainty_deg = 0.5
[[condition]]
rpm = 20
angle_deg = 32.0
uncertainty_deg = 0.5
)";

TEST(CampaignDriver, AScreenedOutSetRunsOnlyItsScreeningSpeed) {
  ScratchDir dir("driver-screen");
  const CampaignSpec spec = load_campaign(dir.write("c.toml", screening_campaign));
  ASSERT_TRUE(spec.design.screen_rpm.has_value());
  EXPECT_EQ(*spec.design.screen_rpm, 20.0);  // the median of 10, 30, 20
  std::set<int> killed_after;
  {
    Store store = Store::create(dir.path() / "c.sqlite", spec.name, definition_hash(spec), spec.parameter_names());
    CampaignDriver d(spec, store, dir.path(), false);
    d.set_parallel(2);
    drive(d, 2, 9);  // "killed" after 9 runs
  }
  Store store = Store::open_for_resume(dir.path() / "c.sqlite", definition_hash(spec));
  CampaignDriver d(spec, store, dir.path(), false);
  d.set_parallel(2);
  const std::vector<RunRecord> before = store.runs();
  const DriveLog log = drive(d, 2);
  EXPECT_TRUE(d.complete());
  std::map<int, std::vector<RunRecord>> by_set;
  for (const RunRecord& r : store.runs()) by_set[r.point].push_back(r);
  int screened = 0, passed = 0;
  for (const auto& [point, runs] : by_set) {
    const auto at20 = std::find_if(runs.begin(), runs.end(), [](const RunRecord& r) { return r.rpm == 20; });
    ASSERT_NE(at20, runs.end()) << "set " << point << " has no run at the screening speed";
    const bool out = std::fabs(at20->angle.mean - 32.0) > 3.0;
    EXPECT_EQ(runs.size(), out ? 1u : 3u) << "set " << point << " at 20 rpm: " << at20->angle.mean;
    (out ? screened : passed) += 1;
  }
  int screened_before = 0;
  for (const RunRecord& r : before) screened_before += r.rpm == 20 && std::fabs(r.angle.mean - 32.0) > 3.0 ? 1 : 0;
  std::printf("[screen] %d sets screened out, %d passed; %d runs and %d screened-out sets before the kill\n", screened,
              passed, static_cast<int>(before.size()), screened_before);
  EXPECT_GE(screened, 1);
  EXPECT_GE(passed, 1);
  EXPECT_GE(screened_before, 1);  // so that the resume has one not to rerun
  EXPECT_EQ(static_cast<int>(by_set.size()), 10);  // the budget: a screened-out set counts as a set
  // every set's first run is its screening run, this session and before
  std::map<int, double> first_rpm;
  for (const RunRecord& r : before) first_rpm.emplace(r.point, r.rpm);
  for (const Job& j : log.started) {
    if (j.kind == JobKind::run) first_rpm.emplace(j.point, j.rpm);
  }
  for (const auto& [point, rpm] : first_rpm) {
    bool stored_before = false;
    for (const RunRecord& r : before) stored_before = stored_before || r.point == point;
    if (!stored_before) {
      EXPECT_EQ(rpm, 20.0) << "set " << point << " started at " << rpm << " rpm";
    }
  }
  // nothing of a set screened out before the "kill" ran again
  for (const Job& j : log.started) {
    for (const RunRecord& r : before) {
      if (r.point == j.point && r.rpm == 20 && std::fabs(r.angle.mean - 32.0) > 3.0) {
        EXPECT_NE(j.kind, JobKind::run) << "set " << j.point << " was screened out before the kill and ran again";
      }
    }
  }
  EXPECT_EQ(d.progress().total, d.progress().done + d.progress().failed);  // the total counts no screened-out runs
}

TEST(CampaignSpec, ScreeningIsCheckedWhenTheCampaignIsRead) {
  ScratchDir dir("spec-screen");
  const std::string text = screening_campaign;
  const auto refused = [&](const std::string& from, const std::string& to, const std::string& says) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    try {
      (void)load_campaign(dir.write("bad.toml", t));
      ADD_FAILURE() << "accepted: " << to;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.toml"), std::string::npos) << e.what();
    }
  };
  refused("screen_deg = 3.0", "screen_deg = 3.0\nscreen_rpm = 25", "none of the conditions' speeds");
  refused("screen_deg = 3.0", "screen_deg = -1", "screen_deg must be >= 0");
  refused("screen_deg = 3.0", "screen_rpm = 20", "screen_deg is not");
  refused("kind = \"sequential\"", "kind = \"latin_hypercube\"\npoints = 4", "screen_deg");
}

TEST(CampaignDriver, FailedFillMarksItsRunsFailed) {
  ScratchDir dir("driver-failfill");
  const CampaignSpec spec = load_campaign(dir.write("c.toml", synthetic_campaign()));
  Store store = Store::create(dir.path() / "c.sqlite", spec.name, definition_hash(spec), spec.parameter_names());
  CampaignDriver d(spec, store, dir.path(), false);
  const std::optional<Job> fill = d.next_job();
  ASSERT_TRUE(fill && fill->kind == JobKind::settle);
  JobOutcome bad;
  bad.message = "exit status 2";
  d.finish(*fill, bad);
  EXPECT_EQ(d.progress().failed, 2);
  ASSERT_EQ(store.runs().size(), 2u);
  EXPECT_EQ(store.runs()[0].status, "failed");
  EXPECT_NE(store.runs()[0].message.find("fill failed"), std::string::npos);
}

TEST(CampaignDriver, SurrogateSearchStopsWithinItsBudget) {
  ScratchDir dir("driver-surrogate");
  const std::string text = synthetic_campaign(
      "\n[design]\nkind = \"surrogate\"\ninitial_points = 4\nbudget = 7\nseed = 2\n");
  std::string t = text;
  for (const char* lv : {"levels = [0, 0.25, 0.5, 0.75, 1.0]\n"}) {
    std::size_t pos;
    while ((pos = t.find(lv)) != std::string::npos) t.replace(pos, std::string(lv).size(), "bounds = [0, 1]\n");
  }
  const CampaignSpec spec = load_campaign(dir.write("c.toml", t));
  Store store = Store::create(dir.path() / "c.sqlite", spec.name, definition_hash(spec), spec.parameter_names());
  CampaignDriver d(spec, store, dir.path(), false);
  const DriveLog log = drive(d, 3);
  EXPECT_TRUE(d.complete());
  EXPECT_GE(log.settles, 4);
  EXPECT_LE(log.settles, 7);
  EXPECT_EQ(store.runs().size(), static_cast<std::size_t>(log.settles) * 2);
}

TEST(ProgressReporter, TheEtaIsTheWallTimePerRunFinishedTimesTheRunsLeft) {
  ProgressReporter p(2);
  EXPECT_FALSE(p.eta_s(10).has_value());
  Job fill, ladder;
  fill.kind = JobKind::settle;
  ladder.kind = JobKind::ladder;
  ladder.ladder_runs = {1, 2, 3, 4, 5};
  p.job_finished(fill, 40.0);
  EXPECT_FALSE(p.eta_s(10).has_value());  // a fill gives no run
  p.job_finished(ladder, 2000.0);         // five runs in one job
  // (40 + 2000) s / 5 runs = 408 s per run; 10 runs left on 2 slots
  EXPECT_DOUBLE_EQ(*p.eta_s(10), 408.0 * 10 / 2);
  Job run;
  p.job_finished(run, 1020.0);
  EXPECT_DOUBLE_EQ(*p.eta_s(4), 3060.0 / 6 * 4 / 2);
}

TEST(PlanSlots, FillsTheCores) {
  EXPECT_EQ(plan_slots(16, 0, 0, 125).runs_at_once, 16);  // more jobs than cores: one thread each
  EXPECT_EQ(plan_slots(16, 0, 0, 125).threads_per_run, 1);
  EXPECT_EQ(plan_slots(16, 0, 0, 4).threads_per_run, 4);  // few jobs: share the cores
  EXPECT_EQ(plan_slots(16, 0, 4, 125).runs_at_once, 4);   // threads given: cores / threads runs
  EXPECT_EQ(plan_slots(16, 2, 0, 125).threads_per_run, 8);
  EXPECT_EQ(plan_slots(2, 0, 8, 125).runs_at_once, 1);
}

}  // namespace
}  // namespace grancal::campaign
